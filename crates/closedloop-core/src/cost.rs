//! The thesis' generic loss term (Eq. A.1, Appendix A.1.3):
//!
//! l(z) = ½ α ‖z‖² + β √(γ + ‖z‖²),  γ = 1e-5 by default.
//!
//! The squared term gives smooth convergence near the target, the Huber-like root term a
//! constant pull far from it. Value, gradient and Hessian are analytic, as LQR-based
//! trajectory optimisation needs them.
//!
//! [`LossShape::Log`] replaces the root by ½ β log(γ + ‖z‖²) — the form the author's
//! reference implementation (`evallogl2term`, the default of its end-effector costs) used in
//! the chapter-3 experiments: its pull grows as z → 0, sharpening the final approach. Its
//! Hessian is not positive semi-definite far from the target (log is concave there).

use serde::{Deserialize, Serialize};

/// The shape of the β part of [`LossTerm`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LossShape {
    /// β √(γ + ‖z‖²) (thesis Eq. A.1).
    #[default]
    Sqrt,
    /// ½ β log(γ + ‖z‖²) (the reference implementation's `evallogl2term`).
    Log,
}

/// l(z) = ½α‖z‖² + β√(γ+‖z‖²) (or ½β log(γ+‖z‖²), [`LossShape::Log`]) with its derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LossTerm {
    /// Weight of the squared ℓ2 term.
    pub alpha: f64,
    /// Weight of the Huber-style root term.
    pub beta: f64,
    /// Smoothing constant inside the root (thesis: 1e-5).
    pub gamma: f64,
    /// Root (Eq. A.1) or log.
    #[serde(default)]
    pub shape: LossShape,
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
            shape: LossShape::Sqrt,
        }
    }

    /// ½α‖z‖² + ½β log(γ + ‖z‖²), the reference implementation's end-effector loss.
    pub fn log(alpha: f64, beta: f64, gamma: f64) -> Self {
        Self {
            alpha,
            beta,
            gamma,
            shape: LossShape::Log,
        }
    }

    /// l(z).
    pub fn value(&self, z: &[f64]) -> f64 {
        let s = sq_norm(z);
        let b = match self.shape {
            LossShape::Sqrt => (self.gamma + s).sqrt(),
            LossShape::Log => 0.5 * (self.gamma + s).ln(),
        };
        0.5 * self.alpha * s + self.beta * b
    }

    /// (ρ, c) with ∇ of the β part = β ρ z and its Hessian β (ρ I − c z zᵀ): ρ = 1/r,
    /// c = 1/r³ for the root (r = √(γ+‖z‖²)); ρ = 1/p, c = 2/p² for the log (p = γ+‖z‖²).
    fn radial(&self, z: &[f64]) -> (f64, f64) {
        let p = self.gamma + sq_norm(z);
        match self.shape {
            LossShape::Sqrt => {
                let r = p.sqrt();
                (1.0 / r, 1.0 / (r * r * r))
            }
            LossShape::Log => (1.0 / p, 2.0 / (p * p)),
        }
    }

    /// ∇l(z) = α z + β ρ z (ρ = 1/√(γ+‖z‖²), or 1/(γ+‖z‖²) for the log shape).
    pub fn gradient(&self, z: &[f64]) -> Vec<f64> {
        let (rho, _) = self.radial(z);
        z.iter()
            .map(|zi| self.alpha * zi + self.beta * rho * zi)
            .collect()
    }

    /// ∇²l(z) = α I + β (ρ I − c z zᵀ): c = 1/r³ for the root, 2/(γ+‖z‖²)² for the log;
    /// row-major n×n.
    pub fn hessian(&self, z: &[f64]) -> Vec<f64> {
        let n = z.len();
        let (rho, c) = self.radial(z);
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let eye = if i == j { 1.0 } else { 0.0 };
                h[i * n + j] = self.alpha * eye + self.beta * (rho * eye - c * z[i] * z[j]);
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
        fn log_shape_derivatives_match_finite_differences(
            z in prop::collection::vec(-2.0f64..2.0, 1..4),
            alpha in 0.0f64..10.0, beta in 0.0f64..2.0, gamma in 1e-3f64..1.0,
        ) {
            let l = LossTerm::log(alpha, beta, gamma);
            let n = z.len();
            let (g, h) = (l.gradient(&z), l.hessian(&z));
            let eps = 1e-6;
            for j in 0..n {
                let mut zp = z.clone(); zp[j] += eps;
                let mut zm = z.clone(); zm[j] -= eps;
                let fd = (l.value(&zp) - l.value(&zm)) / (2.0 * eps);
                prop_assert!((fd - g[j]).abs() < 1e-4 * (1.0 + g[j].abs()), "grad {j}: {fd} vs {}", g[j]);
                let (gp, gm) = (l.gradient(&zp), l.gradient(&zm));
                for i in 0..n {
                    let fd = (gp[i] - gm[i]) / (2.0 * eps);
                    prop_assert!((fd - h[i * n + j]).abs() < 1e-3 * (1.0 + fd.abs()));
                }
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
