//! The latent intention i ~ p(i) of the intention GAN (thesis Sec. 6.4–6.5): categorical
//! with k values (fed one-hot), or continuous, uniform in [−1, 1]^d (as InfoGAN). Parsed
//! from the command line's `categorical:K` / `continuous` / `continuous:D`; sampled per
//! episode; enumerated for evaluation (every category; the continuous values −1 to 1 in
//! steps of 0.2, Fig. 6.3). It does not condition any network (closedloop-nets'
//! `MultimodalPolicy` takes the vector).

use crate::ImitationError;
use closedloop_core::seed::Rng;
use closedloop_nets::Latent;
use rand::RngExt;
use std::fmt;
use std::str::FromStr;

/// A latent specification.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LatentSpec(pub Latent);

impl FromStr for LatentSpec {
    type Err = ImitationError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why: &str| {
            ImitationError::Config(format!(
                "latent {s:?}: {why} (expected categorical:K or continuous[:D], K, D >= 1)"
            ))
        };
        let (kind, n) = match s.split_once(':') {
            Some((k, n)) => (k, Some(n)),
            None => (s, None),
        };
        let count = |n: Option<&str>, default: Option<usize>| -> Result<usize, ImitationError> {
            let v = match (n, default) {
                (Some(n), _) => n
                    .parse::<usize>()
                    .map_err(|_| bad(&format!("{n:?} is not a count")))?,
                (None, Some(d)) => d,
                (None, None) => return Err(bad("the number of values is missing")),
            };
            if v == 0 {
                return Err(bad("it needs at least one value"));
            }
            Ok(v)
        };
        match kind {
            "categorical" => Ok(Self(Latent::Categorical(count(n, None)?))),
            "continuous" => Ok(Self(Latent::Continuous(count(n, Some(1))?))),
            other => Err(bad(&format!("unknown kind {other:?}"))),
        }
    }
}

impl fmt::Display for LatentSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Latent::Categorical(k) => write!(f, "categorical:{k}"),
            Latent::Continuous(d) => write!(f, "continuous:{d}"),
        }
    }
}

impl LatentSpec {
    /// Width of the intention vector.
    pub fn dim(self) -> usize {
        self.0.dim()
    }

    /// One draw from p(i): a one-hot row, or a uniform vector in [−1, 1]^d.
    pub fn sample(self, rng: &mut Rng) -> Vec<f64> {
        match self.0 {
            Latent::Categorical(k) => one_hot(k, rng.random_range(0..k)),
            Latent::Continuous(d) => (0..d).map(|_| rng.random_range(-1.0..=1.0)).collect(),
        }
    }

    /// The intentions an evaluation rolls out: every category; for a continuous latent,
    /// −1 to 1 in steps of 0.2 along each axis (the other coordinates 0).
    pub fn grid(self) -> Vec<Vec<f64>> {
        match self.0 {
            Latent::Categorical(k) => (0..k).map(|j| one_hot(k, j)).collect(),
            Latent::Continuous(d) => (0..d)
                .flat_map(|axis| {
                    (0..=10).map(move |s| {
                        let mut v = vec![0.0; d];
                        v[axis] = -1.0 + 0.2 * f64::from(s);
                        v
                    })
                })
                .collect(),
        }
    }
}

/// Row `j` of the k × k identity.
pub fn one_hot(k: usize, j: usize) -> Vec<f64> {
    let mut v = vec![0.0; k];
    v[j] = 1.0;
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::seed::rng_from_seed;
    use proptest::prelude::*;

    #[test]
    fn specs_parse_print_and_refuse_nonsense() {
        let c: LatentSpec = "categorical:4".parse().expect("parse");
        assert_eq!(c, LatentSpec(Latent::Categorical(4)));
        assert_eq!(c.to_string(), "categorical:4");
        assert_eq!(
            "continuous".parse::<LatentSpec>().ok(),
            Some(LatentSpec(Latent::Continuous(1)))
        );
        for bad in [
            "categorical:0",
            "categorical",
            "categorical:x",
            "gaussian:2",
            "continuous:0",
        ] {
            let e = bad.parse::<LatentSpec>().expect_err(bad).to_string();
            assert!(
                e.contains(bad) && e.contains("expected categorical:K"),
                "{e}"
            );
        }
        let grid = LatentSpec(Latent::Continuous(1)).grid();
        assert_eq!(grid.len(), 11);
        assert!((grid[0][0] + 1.0).abs() < 1e-12 && (grid[10][0] - 1.0).abs() < 1e-12);
        assert_eq!(c.grid().len(), 4);
    }

    proptest! {
        #[test]
        fn samples_lie_in_the_support(seed in 0u64..1000, k in 1usize..6) {
            let mut rng = rng_from_seed(seed);
            let c = LatentSpec(Latent::Categorical(k)).sample(&mut rng);
            prop_assert_eq!(c.len(), k);
            prop_assert_eq!(c.iter().filter(|v| **v == 1.0).count(), 1);
            prop_assert!(c.iter().all(|v| *v == 0.0 || *v == 1.0));
            let u = LatentSpec(Latent::Continuous(k)).sample(&mut rng);
            prop_assert!(u.iter().all(|v| (-1.0..=1.0).contains(v)));
        }
    }
}
