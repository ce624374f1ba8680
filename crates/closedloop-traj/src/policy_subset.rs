//! A global policy that sees only some state dimensions (the reference's `obs_include`:
//! its door network reads the joint angles and velocities, not the end-effector points the
//! trajectory optimiser's state also holds). The trainer still hands it full states —
//! linearisation, sampling and fitting work on the full x — and the wrapper picks the
//! inputs, so the policy's gains on the other dimensions are zero.

use crate::policy::GlobalPolicy;
use nalgebra::{DMatrix, DVector};

/// `inner` applied to `x[indices]`.
pub struct InputSubset {
    inner: Box<dyn GlobalPolicy>,
    indices: Vec<usize>,
    dx: usize,
}

impl InputSubset {
    /// Wraps `inner` (of `indices.len()` inputs) for states of `dx` dimensions; None if
    /// an index is out of range or the sizes disagree.
    pub fn new(inner: Box<dyn GlobalPolicy>, indices: Vec<usize>, dx: usize) -> Option<Self> {
        (inner.dx() == indices.len() && indices.iter().all(|&i| i < dx)).then_some(Self {
            inner,
            indices,
            dx,
        })
    }

    /// The state dimensions the policy reads.
    pub fn indices(&self) -> &[usize] {
        &self.indices
    }

    /// The wrapped policy.
    pub fn inner(&self) -> &dyn GlobalPolicy {
        &*self.inner
    }

    fn pick(&self, x: &[f64]) -> Vec<f64> {
        self.indices.iter().map(|&i| x[i]).collect()
    }

    fn pick_all(&self, x: &[DVector<f64>]) -> Vec<DVector<f64>> {
        x.iter()
            .map(|v| DVector::from_vec(self.pick(v.as_slice())))
            .collect()
    }
}

impl GlobalPolicy for InputSubset {
    fn dx(&self) -> usize {
        self.dx
    }
    fn du(&self) -> usize {
        self.inner.du()
    }
    fn mean(&self, x: &[f64]) -> Vec<f64> {
        self.inner.mean(&self.pick(x))
    }
    fn covariance(&self) -> &DMatrix<f64> {
        self.inner.covariance()
    }
    fn set_covariance(&mut self, cov: DMatrix<f64>) {
        self.inner.set_covariance(cov);
    }
    fn fit(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        weights: &[f64],
        seed: u64,
    ) -> f64 {
        let x = self.pick_all(x);
        self.inner.fit(&x, targets, weights, seed)
    }
    fn fit_precision(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        precisions: &[DMatrix<f64>],
        seed: u64,
    ) -> f64 {
        let x = self.pick_all(x);
        self.inner.fit_precision(&x, targets, precisions, seed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::{LinearPolicy, linearize};

    #[test]
    fn the_unseen_dimensions_get_no_gain() {
        let mut inner = LinearPolicy::new(1, 1, 0.5);
        inner.weight = DMatrix::from_element(1, 1, 2.0);
        let pi = InputSubset::new(Box::new(inner), vec![1], 3).expect("fits");
        assert_eq!(pi.mean(&[7.0, 0.5, -3.0]), vec![1.0]);
        let lin = linearize(&pi, &[DVector::from_vec(vec![7.0, 0.5, -3.0])]);
        let k = &lin.gains[0];
        assert!(k[(0, 0)].abs() < 1e-9 && (k[(0, 1)] - 2.0).abs() < 1e-6 && k[(0, 2)].abs() < 1e-9);
        assert!(InputSubset::new(Box::new(LinearPolicy::new(1, 1, 0.5)), vec![3], 3).is_none());
    }
}
