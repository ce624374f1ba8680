//! The thesis' generic loss term (Eq. A.1, Appendix A.1.3):
//!
//! l(z) = ½ α ‖z‖² + β √(γ + ‖z‖²),  γ = 1e-5 by default.
//!
//! The squared term gives smooth convergence near the target, the Huber-like root term a
//! constant pull far from it. Value, gradient and Hessian are analytic, as LQR-based
//! trajectory optimisation needs them.

use serde::{Deserialize, Serialize};

/// l(z) = ½α‖z‖² + β√(γ+‖z‖²) with its derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LossTerm {
    /// Weight of the squared ℓ2 term.
    pub alpha: f64,
    /// Weight of the Huber-style root term.
    pub beta: f64,
    /// Smoothing constant inside the root (thesis: 1e-5).
    pub gamma: f64,
}

impl LossTerm {
    /// The thesis' default γ.
    pub const DEFAULT_GAMMA: f64 = 1e-5;

    /// A term with the given weights and the default γ.
    pub fn new(alpha: f64, beta: f64) -> Self {
        Self {
            alpha,
            beta,
            gamma: Self::DEFAULT_GAMMA,
        }
    }

    /// l(z).
    pub fn value(&self, z: &[f64]) -> f64 {
        let s = sq_norm(z);
        0.5 * self.alpha * s + self.beta * (self.gamma + s).sqrt()
    }

    /// ∇l(z) = α z + β z / √(γ+‖z‖²).
    pub fn gradient(&self, z: &[f64]) -> Vec<f64> {
        let r = (self.gamma + sq_norm(z)).sqrt();
        z.iter()
            .map(|zi| self.alpha * zi + self.beta * zi / r)
            .collect()
    }

    /// ∇²l(z) = α I + β (I/r − z zᵀ/r³), r = √(γ+‖z‖²); row-major n×n.
    pub fn hessian(&self, z: &[f64]) -> Vec<f64> {
        let n = z.len();
        let r = (self.gamma + sq_norm(z)).sqrt();
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let eye = if i == j { 1.0 } else { 0.0 };
                h[i * n + j] = self.alpha * eye + self.beta * (eye / r - z[i] * z[j] / (r * r * r));
            }
        }
        h
    }
}

fn sq_norm(z: &[f64]) -> f64 {
    z.iter().map(|v| v * v).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn zero_is_minimum() {
        let l = LossTerm::new(10.0, 0.1);
        assert!((l.value(&[0.0, 0.0]) - 0.1 * 1e-5f64.sqrt()).abs() < 1e-15);
        assert!(l.gradient(&[0.0, 0.0]).iter().all(|g| *g == 0.0));
    }

    proptest! {
        #[test]
        fn gradient_matches_finite_differences(
            z in prop::collection::vec(-2.0f64..2.0, 1..5),
            alpha in 0.0f64..10.0, beta in 0.0f64..2.0,
        ) {
            let l = LossTerm::new(alpha, beta);
            let g = l.gradient(&z);
            let eps = 1e-6;
            for i in 0..z.len() {
                let mut zp = z.clone(); zp[i] += eps;
                let mut zm = z.clone(); zm[i] -= eps;
                let fd = (l.value(&zp) - l.value(&zm)) / (2.0 * eps);
                prop_assert!((fd - g[i]).abs() < 1e-4 * (1.0 + g[i].abs()), "dim {i}: fd {fd} vs {}", g[i]);
            }
        }

        #[test]
        fn hessian_matches_gradient_differences_and_is_psd(
            z in prop::collection::vec(-2.0f64..2.0, 1..4),
            alpha in 0.0f64..10.0, beta in 0.0f64..2.0,
        ) {
            let l = LossTerm::new(alpha, beta);
            let n = z.len();
            let h = l.hessian(&z);
            let eps = 1e-6;
            for j in 0..n {
                let mut zp = z.clone(); zp[j] += eps;
                let mut zm = z.clone(); zm[j] -= eps;
                let (gp, gm) = (l.gradient(&zp), l.gradient(&zm));
                for i in 0..n {
                    let fd = (gp[i] - gm[i]) / (2.0 * eps);
                    prop_assert!((fd - h[i * n + j]).abs() < 1e-3 * (1.0 + fd.abs()));
                }
            }
            // l is convex: vᵀHv ≥ 0 for the coordinate and diagonal directions.
            for i in 0..n { prop_assert!(h[i * n + i] >= -1e-12); }
            let quad: f64 = h.iter().sum();
            prop_assert!(quad >= -1e-9);
        }
    }
}
