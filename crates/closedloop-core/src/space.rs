//! Named box spaces: every dimension carries a name (an MJCF joint, actuator, sensor or body
//! coordinate, e.g. `qpos:shoulder`) and bounds.

use serde::{Deserialize, Serialize};

/// A box in R^n with a name per dimension. Unbounded dimensions use ±infinity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxSpace {
    /// Lower bound per dimension.
    pub low: Vec<f64>,
    /// Upper bound per dimension.
    pub high: Vec<f64>,
    /// Name per dimension.
    pub names: Vec<String>,
}

impl BoxSpace {
    /// A space with the given bounds and names.
    ///
    /// # Panics
    /// If the three vectors differ in length or a lower bound exceeds its upper bound; both are
    /// programming errors in the code that builds the space.
    pub fn new(low: Vec<f64>, high: Vec<f64>, names: Vec<String>) -> Self {
        assert_eq!(low.len(), high.len(), "BoxSpace bounds differ in length");
        assert_eq!(low.len(), names.len(), "BoxSpace names differ in length");
        assert!(
            low.iter().zip(&high).all(|(l, h)| l <= h),
            "BoxSpace lower bound above upper bound"
        );
        Self { low, high, names }
    }

    /// An unbounded space with the given names.
    pub fn unbounded(names: Vec<String>) -> Self {
        let n = names.len();
        Self::new(vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n], names)
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// Whether `x` has the right length and lies inside the bounds.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.low.iter().zip(&self.high))
                .all(|(v, (l, h))| *v >= *l && *v <= *h)
    }

    /// Clips `x` into the bounds, in place.
    pub fn clip(&self, x: &mut [f64]) {
        for (v, (l, h)) in x.iter_mut().zip(self.low.iter().zip(&self.high)) {
            *v = v.clamp(*l, *h);
        }
    }

    /// Index of the dimension called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// A uniform sample inside the bounds; dimensions with an infinite bound are drawn from
    /// [-1, 1].
    pub fn sample(&self, rng: &mut crate::seed::Rng) -> Vec<f64> {
        use rand::RngExt;
        self.low
            .iter()
            .zip(&self.high)
            .map(|(&l, &h)| {
                if l.is_finite() && h.is_finite() {
                    rng.random_range(l..=h)
                } else {
                    rng.random_range(-1.0..=1.0)
                }
            })
            .collect()
    }

    /// Whether every dimension has finite bounds.
    pub fn is_bounded(&self) -> bool {
        self.low.iter().chain(&self.high).all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_and_contains() {
        let s = BoxSpace::new(
            vec![-1.0, 0.0],
            vec![1.0, 2.0],
            vec!["a".into(), "b".into()],
        );
        let mut x = [3.0, -1.0];
        assert!(!s.contains(&x));
        s.clip(&mut x);
        assert_eq!(x, [1.0, 0.0]);
        assert!(s.contains(&x));
        assert_eq!(s.index_of("b"), Some(1));
        assert!(s.is_bounded());
        assert!(!BoxSpace::unbounded(vec!["z".into()]).is_bounded());
    }
}
