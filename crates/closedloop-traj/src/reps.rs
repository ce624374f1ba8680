//! Episodic relative entropy policy search (Peters et al. 2010; thesis Sec. 2.5.2, 4.4.2)
//! over a full-covariance Gaussian search distribution N(μ, Σ) of parameters θ.
//!
//! Each update weights the sampled θ_i by w_i ∝ exp(−J_i/η), η minimising the REPS dual
//! g(η) = ηε + η log (1/N) Σ exp(−J_i/η) with η ≥ `min_temperature` (the same dual as PI2's
//! per-step one, [`crate::pi2::temperature`]), and refits μ, Σ by weighted maximum
//! likelihood; Σ is floored at `min_variance`. Optionally the refit of Σ counts the old Σ
//! as `prior_samples` samples (a MAP refit, Σ ← (n_eff Σ_w + n₀ Σ_old) / (n_eff + n₀) with
//! n_eff = 1 / Σ w_i²): with fewer effective samples than parameters the weighted ML
//! covariance is rank-deficient and exploration collapses onto the span of the few
//! weighted samples. There are no state features (contextual REPS is out of scope).

use crate::pi2::{softmax_weights, temperature};
use crate::spd::{cholesky_jitter, floor_eigenvalues};
use closedloop_core::seed::{Rng, standard_normal};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// REPS settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RepsConfig {
    /// KL bound ε between successive search distributions (nats).
    pub kl_bound: f64,
    /// Smallest temperature.
    pub min_temperature: f64,
    /// Floor of Σ's eigenvalues.
    pub min_variance: f64,
    /// Weight n₀ of the old Σ in its refit, in samples (0: plain weighted ML).
    #[serde(default)]
    pub prior_samples: f64,
}

impl Default for RepsConfig {
    fn default() -> Self {
        Self {
            kl_bound: 0.5,
            min_temperature: 1e-6,
            min_variance: 1e-10,
            prior_samples: 0.0,
        }
    }
}

/// REPS sample weights for costs `j` (sum to one) and the temperature used.
pub fn reps_weights(j: &[f64], cfg: &RepsConfig) -> (Vec<f64>, f64) {
    let eta = temperature(j, cfg.kl_bound, cfg.min_temperature);
    (softmax_weights(j, eta).0, eta)
}

/// A Gaussian search distribution over parameter vectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaussianSearch {
    /// Mean μ.
    pub mean: DVector<f64>,
    /// Covariance Σ.
    pub cov: DMatrix<f64>,
}

impl GaussianSearch {
    /// N(mean, diag(std²)).
    pub fn new(mean: &[f64], std: &[f64]) -> Self {
        Self {
            mean: DVector::from_column_slice(mean),
            cov: DMatrix::from_diagonal(&DVector::from_iterator(
                std.len(),
                std.iter().map(|s| s * s),
            )),
        }
    }

    /// Draws one θ.
    pub fn sample(&self, rng: &mut Rng) -> DVector<f64> {
        let l = cholesky_jitter(&self.cov).0.l();
        let e = DVector::from_iterator(
            self.mean.len(),
            (0..self.mean.len()).map(|_| standard_normal(rng)),
        );
        &self.mean + l * e
    }

    /// One REPS update from samples θ_i and their costs J_i; returns the temperature.
    pub fn update(&mut self, thetas: &[DVector<f64>], costs: &[f64], cfg: &RepsConfig) -> f64 {
        let (w, eta) = reps_weights(costs, cfg);
        let mut mean = DVector::zeros(self.mean.len());
        for (t, wi) in thetas.iter().zip(&w) {
            mean += t * *wi;
        }
        let mut cov = DMatrix::zeros(self.mean.len(), self.mean.len());
        for (t, wi) in thetas.iter().zip(&w) {
            let d = t - &mean;
            cov += &d * d.transpose() * *wi;
        }
        if cfg.prior_samples > 0.0 {
            let n_eff = 1.0 / w.iter().map(|wi| wi * wi).sum::<f64>().max(1e-300);
            cov = (cov * n_eff + &self.cov * cfg.prior_samples) / (n_eff + cfg.prior_samples);
        }
        self.mean = mean;
        self.cov = floor_eigenvalues(&cov, cfg.min_variance);
        eta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::rng_from_seed;

    #[test]
    fn minimises_a_quadratic() {
        let mut s = GaussianSearch::new(&[2.0, -1.0], &[1.0, 1.0]);
        let mut rng = rng_from_seed(5);
        let f = |t: &DVector<f64>| (t[0] - 0.5).powi(2) + 3.0 * (t[1] - 0.2).powi(2);
        for _ in 0..60 {
            let th: Vec<_> = (0..30).map(|_| s.sample(&mut rng)).collect();
            let j: Vec<f64> = th.iter().map(f).collect();
            s.update(&th, &j, &RepsConfig::default());
        }
        assert!(f(&s.mean) < 1e-3, "{}", s.mean);
        assert!(s.cov.iter().all(|v| v.is_finite()));
    }

    /// Few effective samples in many dimensions: plain ML leaves Σ rank-deficient (almost
    /// no exploration off the weighted samples' span); the prior keeps every direction.
    #[test]
    fn prior_samples_keep_the_covariance_full_rank() {
        let dims = 20;
        let mut rng = rng_from_seed(9);
        let start = GaussianSearch::new(&vec![0.0; dims], &vec![1.0; dims]);
        let th: Vec<_> = (0..40).map(|_| start.sample(&mut rng)).collect();
        // Only 5 samples earn anything: n_eff ≈ 5 < 20 dimensions.
        let j: Vec<f64> = (0..40).map(|i| if i < 5 { -1.0 } else { 0.0 }).collect();
        let smallest = |cfg: &RepsConfig| {
            let mut s = start.clone();
            s.update(&th, &j, cfg);
            nalgebra::SymmetricEigen::new(s.cov).eigenvalues.min()
        };
        let plain = RepsConfig {
            kl_bound: 5.0,
            ..RepsConfig::default()
        };
        let prior = RepsConfig {
            prior_samples: 20.0,
            ..plain
        };
        assert!(smallest(&plain) < 1e-6, "{}", smallest(&plain));
        // (n_eff · 0 + 20 · 1) / (n_eff + 20) ≥ 0.7 for n_eff ≤ ~8.
        assert!(smallest(&prior) > 0.6, "{}", smallest(&prior));
    }
}
