//! MDGPS' parts of an iteration (thesis Sec. 3.5, as the reference implementation runs
//! them): the step rule shared by all conditions, the precision-weighted supervised step
//! and MDGPS-PI2's −log π cost term. The driver calls them; they do not sample.

use super::config::PolicyWeights;
use super::driver::Trainer;
use super::local;
use super::replay::FitBatch;
use crate::Samples;
use crate::cost::QuadraticCost;
use crate::policy::GlobalPolicy;
use nalgebra::{DMatrix, DVector};

/// One condition's fitted dynamics, cost expansion, policy linearisation and MDGPS-PI2
/// extra cost.
pub(super) type ModelOf = (
    crate::dynamics::LinearDynamics,
    QuadraticCost,
    Option<crate::Tvlg>,
    Option<Vec<Vec<f64>>>,
);

impl Trainer {
    /// MDGPS-LQR-FLM's step rule, one multiplier for all conditions (the reference's
    /// `_stepadjust`, Laplace variant): with π̄ the policy's linearisation (the controller
    /// itself before the policy's first fit) and p the local controller the last step made,
    /// predicted = mean_m ℓ(π̄_prev; model_prev) − mean_m ℓ(p; model_prev), actual =
    /// mean_m ℓ(π̄_prev; model_prev) − mean_m ℓ(π̄_now; model_now).
    pub(super) fn adapt_shared_step(&mut self, models: &[ModelOf]) {
        let (mut before, mut predicted, mut now) = (0.0, 0.0, 0.0);
        for (l, (d, q, reference, _)) in self.locals.iter().zip(models) {
            let Some(prev) = &l.previous else { return };
            before += local::laplace(&prev.reference, &prev.dynamics, &prev.cost);
            predicted += local::laplace(&l.controller, &prev.dynamics, &prev.cost);
            now += local::laplace(reference.as_ref().unwrap_or(&l.controller), d, q);
        }
        let n = models.len().max(1) as f64;
        let (before, predicted, now) = (before / n, predicted / n, now / n);
        for l in &mut self.locals {
            l.scale_step(&self.config, before - predicted, before - now);
        }
    }

    /// Supervised MDGPS step: π(x_{i,t}) → the new local mean at x_{i,t}, weighted by
    /// C_t⁻¹ with Σ_π = diag(1 / mean diag C_t⁻¹) (`PolicyWeights::Precision`, the
    /// reference's `_update_policy` and `policy_opt.update`), or uniformly with
    /// Σ_π = mean C_t (`PolicyWeights::Uniform`).
    pub(super) fn fit_policy_to_locals(
        &mut self,
        pi: &mut dyn GlobalPolicy,
        all: &[Samples],
    ) -> f64 {
        let du = pi.du();
        let precision = self.config.policy_weights == PolicyWeights::Precision;
        let (mut cov, mut prc) = (DMatrix::zeros(du, du), DMatrix::zeros(du, du));
        let mut count = 0.0;
        let mut batch = FitBatch::default();
        let identity = batch.precision(DMatrix::identity(du, du));
        for (s, l) in all.iter().zip(&self.locals) {
            let inv: Vec<DMatrix<f64>> = l
                .controller
                .covs()
                .iter()
                .map(|c| crate::spd::cholesky_jitter(c).0.inverse())
                .collect();
            let which: Vec<usize> = if precision {
                inv.iter().map(|p| batch.precision(p.clone())).collect()
            } else {
                vec![identity; self.horizon]
            };
            for i in 0..s.len() {
                for (t, &w) in which.iter().enumerate() {
                    let x = &s.x[i][t];
                    batch.push(x.clone(), l.controller.mean_action(t, x.as_slice()), w);
                }
            }
            for (c, p) in l.controller.covs().iter().zip(&inv) {
                cov += c;
                prc += p;
                count += 1.0;
            }
        }
        let seed = self.iteration_seed(3);
        let keep = self.config.policy_replay;
        let loss = self.replay.fit(keep, precision, pi, batch, seed);
        let sigma = if precision {
            let var = (prc / count).diagonal().map(|p| 1.0 / p.max(1e-300));
            DMatrix::from_diagonal(&var)
        } else {
            cov / count
        };
        pi.set_covariance(crate::spd::floor_eigenvalues(
            &sigma,
            self.config.min_variance,
        ));
        loss
    }
}

/// w·(−log π(u_{i,t} | x_{i,t})) up to a constant: ½ w ‖u − π(x)‖²_{Σ_π⁻¹}, [N][T+1].
pub(super) fn policy_cost(pi: &dyn GlobalPolicy, s: &Samples, w: f64) -> Vec<Vec<f64>> {
    let inv = crate::spd::inverse_spd(pi.covariance());
    (0..s.len())
        .map(|i| {
            let mut row: Vec<f64> = (0..s.horizon())
                .map(|t| {
                    let d = &s.u[i][t] - DVector::from_vec(pi.mean(s.x[i][t].as_slice()));
                    0.5 * w * (d.transpose() * &inv * &d)[(0, 0)]
                })
                .collect();
            row.push(0.0);
            row
        })
        .collect()
}
