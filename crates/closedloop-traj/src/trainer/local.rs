//! One local-policy step for one condition: LQR-FLM, PI2 or PILQR against a reference
//! controller (the previous local policy, or the global policy's linearisation under
//! MDGPS), plus LQR-FLM's step-size rule.

use super::config::{Algo, LqrBound, Scheme, TrainConfig};
use crate::cost::QuadraticCost;
use crate::dynamics::LinearDynamics;
use crate::forward::{expected_cost, forward};
use crate::lqr::{lqr_flm, lqr_flm_trajectory};
use crate::pi2::{feedforward, pi2_update};
use crate::pilqr::pilqr_update;
use crate::samples::cost_to_go;
use crate::{Samples, Tvlg};
use serde::{Deserialize, Serialize};

/// What an LQR step-size rule needs from the previous iteration.
#[derive(Debug, Clone)]
pub struct Previous {
    /// The controller that sampled then.
    pub controller: Tvlg,
    /// What the step was bounded against then (the controller itself, or under MDGPS the
    /// global policy's linearisation).
    pub reference: Tvlg,
    /// The dynamics fitted then.
    pub dynamics: LinearDynamics,
    /// The cost approximation then.
    pub cost: QuadraticCost,
}

/// A local policy and its optimiser state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LocalState {
    /// The current controller (the one that samples next).
    pub controller: Tvlg,
    /// LQR dual variables η_t.
    pub eta: Vec<f64>,
    /// KL step multipliers m_t.
    pub step_mult: Vec<f64>,
    /// Previous iteration's model (not saved: a resumed run starts the rule afresh).
    #[serde(skip)]
    pub previous: Option<Previous>,
}

/// Diagnostics of one local step.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct LocalStats {
    /// Mean KL_t of the LQR stage against its reference.
    pub lqr_kl: Option<f64>,
    /// Whether the LQR dual search met every bound.
    pub lqr_converged: Option<bool>,
    /// Mean step multiplier.
    pub step_mult: f64,
    /// Mean PILQR residual ratio.
    pub residual_ratio: Option<f64>,
    /// Whether the update was rejected (non-finite or exploding controller) and the old
    /// controller kept.
    #[serde(default)]
    pub rejected: bool,
}

impl LocalState {
    /// K = 0, k = `offset`, C = `cov` at every step.
    pub fn new(horizon: usize, dx: usize, offset: &[f64], cov: &nalgebra::DMatrix<f64>) -> Self {
        let du = offset.len();
        Self {
            controller: Tvlg::new(
                vec![nalgebra::DMatrix::zeros(du, dx); horizon],
                vec![nalgebra::DVector::from_column_slice(offset); horizon],
                vec![cov.clone(); horizon],
                0.0,
            ),
            eta: vec![1.0; horizon],
            step_mult: vec![1.0; horizon],
            previous: None,
        }
    }

    /// Updates the controller from `s`, with fitted `d` and `q`. `reference` is what the KL
    /// bound is measured against; `sampler` is the controller that drew `s` (None: this
    /// one; on-policy MDGPS: the global policy's linearisation); `extra_cost` is added to
    /// the sampled costs for PI2 (MDGPS' −log π term), [N][T+1].
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        cfg: &TrainConfig,
        s: &Samples,
        d: &LinearDynamics,
        q: &QuadraticCost,
        reference: Option<&Tvlg>,
        sampler: Option<&Tvlg>,
        extra_cost: Option<&[Vec<f64>]>,
    ) -> LocalStats {
        let t_max = self.controller.horizon();
        let reference = reference.unwrap_or(&self.controller).clone();
        let sampler = sampler.unwrap_or(&self.controller).clone();
        let mut stats = LocalStats::default();
        let new = match cfg.algo {
            Algo::Lqr => {
                // MDGPS' rule is shared by all conditions and applied by the driver.
                if !shared_mdgps_step(cfg) {
                    self.adapt_lqr_step(cfg, &sampler, d, q);
                }
                let kl: Vec<f64> = self.step_mult.iter().map(|m| m * cfg.lqr_kl_step).collect();
                let r = match cfg.lqr_bound {
                    LqrBound::Trajectory => {
                        lqr_flm_trajectory(&reference, d, q, &kl, &self.eta, &cfg.lqr)
                    }
                    LqrBound::PerStep => lqr_flm(&reference, d, q, &kl, &self.eta, &cfg.lqr),
                };
                stats.lqr_kl = Some(mean(&r.kl));
                stats.lqr_converged = Some(r.converged);
                self.eta = r.eta;
                r.controller
            }
            Algo::Pi2 => {
                let ffw = feedforward(&sampler, &s.x, &s.u);
                let mut cost = s.cost.clone();
                if let Some(extra) = extra_cost {
                    for (c, e) in cost.iter_mut().zip(extra) {
                        for (a, b) in c.iter_mut().zip(e) {
                            *a += b;
                        }
                    }
                }
                let mut pi2 = cfg.pi2;
                pi2.min_variance = cfg.min_variance;
                pi2_update(&sampler, &ffw, &cost_to_go(&cost), None, &pi2).controller
            }
            Algo::Pilqr => {
                let mut pc = cfg.pilqr;
                pc.lqr.min_variance = cfg.min_variance;
                pc.pi2.min_variance = cfg.min_variance;
                let r = pilqr_update(
                    &sampler,
                    &reference,
                    s,
                    d,
                    q,
                    &self.step_mult,
                    &self.eta,
                    self.previous.is_some(),
                    &pc,
                );
                stats.lqr_kl = Some(mean(&r.lqr.kl));
                stats.lqr_converged = Some(r.lqr.converged);
                stats.residual_ratio = Some(mean(&r.residual_ratio));
                self.eta = r.lqr.eta;
                self.step_mult = r.step_mult;
                r.controller
            }
        };
        self.previous = Some(Previous {
            controller: sampler,
            reference,
            dynamics: d.clone(),
            cost: q.clone(),
        });
        debug_assert_eq!(new.horizon(), t_max);
        if usable(&new, s) {
            self.controller = new;
        } else {
            // A model far outside the data can produce astronomically large (or non-finite)
            // gains; keep the controller that sampled and take smaller steps next time.
            tracing::warn!(
                "rejected a non-finite or exploding controller update; keeping the old one"
            );
            stats.rejected = true;
            for m in &mut self.step_mult {
                *m *= 0.5;
            }
            for e in &mut self.eta {
                *e *= 10.0;
            }
        }
        stats.step_mult = mean(&self.step_mult);
        stats
    }

    /// The reference implementation's rule for LQR-FLM: compare the improvement the last
    /// model predicted with the one the new samples show (both under the Laplace cost
    /// estimate) and scale the step by predicted / (2·(predicted − actual)), in [0.1, 5].
    /// Predicted: the last sampler against the controller the last step made, both under
    /// the last model; actual: the last sampler under the last model against `sampler`
    /// (the one that drew the new samples: this controller, or on-policy the global
    /// policy's linearisation, as the reference's MDGPS `_stepadjust`) under the new one.
    fn adapt_lqr_step(
        &mut self,
        cfg: &TrainConfig,
        sampler: &Tvlg,
        d: &LinearDynamics,
        q: &QuadraticCost,
    ) {
        let Some(prev) = &self.previous else { return };
        let before = laplace(&prev.controller, &prev.dynamics, &prev.cost);
        let predicted = before - laplace(&self.controller, &prev.dynamics, &prev.cost);
        let actual = before - laplace(sampler, d, q);
        self.scale_step(cfg, predicted, actual);
    }

    /// Scales the KL step by predicted / (2·(predicted − actual)) ∈ [0.1, 5], within the
    /// configured bounds (the reference's `_set_new_mult`).
    pub(super) fn scale_step(&mut self, cfg: &TrainConfig, predicted: f64, actual: f64) {
        let mult = (predicted / (2.0 * (predicted - actual).max(1e-4))).clamp(0.1, 5.0);
        let mult = if mult.is_finite() { mult } else { 1.0 };
        let (lo, hi) = cfg.lqr_step_mult;
        for m in &mut self.step_mult {
            *m = (*m * mult).clamp(lo, hi);
        }
    }
}

/// Whether LQR-FLM's step is adapted once for all conditions (MDGPS with
/// `mdgps_shared_step`, the reference's `AlgorithmMDGPS._stepadjust`).
pub(super) fn shared_mdgps_step(cfg: &TrainConfig) -> bool {
    cfg.scheme == Scheme::Mdgps && cfg.algo == Algo::Lqr && cfg.mdgps_shared_step
}

/// Σ_t of the expected cost of `c` under `d`, with `q` (the Laplace estimate).
pub(super) fn laplace(c: &Tvlg, d: &LinearDynamics, q: &QuadraticCost) -> f64 {
    expected_cost(&forward(c, d), q).iter().sum()
}

/// Whether `c` is finite and its mean actions on the sampled states stay within a million
/// times the sampled actions' scale.
fn usable(c: &Tvlg, s: &Samples) -> bool {
    let finite = c
        .gains
        .iter()
        .chain(c.covs())
        .all(|m| m.iter().all(|v| v.is_finite()))
        && c.offsets.iter().all(|k| k.iter().all(|v| v.is_finite()));
    if !finite {
        return false;
    }
    let scale = s.u.iter().flatten().map(|u| u.amax()).fold(0.0, f64::max);
    let limit = 1e6 * (1.0 + scale);
    s.x.iter().all(|xs| {
        (0..c.horizon()).all(|t| {
            c.mean_action(t, xs[t].as_slice())
                .iter()
                .all(|v| v.is_finite() && v.abs() < limit)
        })
    })
}

pub(crate) fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn samples() -> Samples {
        let x = vec![vec![DVector::from_element(2, 1.0); 3]];
        let u = vec![vec![DVector::from_element(1, 0.5); 2]];
        Samples {
            x,
            u: u.clone(),
            noise: u,
            cost: vec![vec![0.0; 3]],
            success: vec![false],
        }
    }

    #[test]
    fn non_finite_and_exploding_controllers_are_not_usable() {
        let s = samples();
        let mut c = Tvlg::constant(2, 2, &[0.0], 1.0);
        assert!(usable(&c, &s));
        c.gains[1] = DMatrix::from_element(1, 2, 1e9);
        assert!(!usable(&c, &s));
        c.gains[1] = DMatrix::zeros(1, 2);
        c.offsets[0] = DVector::from_element(1, f64::NAN);
        assert!(!usable(&c, &s));
    }
}
