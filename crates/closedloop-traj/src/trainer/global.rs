//! Global policy sampling (thesis Algorithm 1, Sec. 2.4.2) and its two baselines
//! (Sec. 2.5.2, Fig. 2.6).
//!
//! Every iteration draws new task instances (reset seeds derived from the run's seed and
//! the iteration), runs the noisy global policy N times on each, and then:
//! - PI-GPS: one PI2 step per instance on the feed-forward part of the global policy's
//!   linearisation (so the KL bound is measured against the old global policy, which
//!   generated the samples), then regression of π onto the new local means at the sampled
//!   states; Σ_π becomes the average of the local covariances. The linearisation is the
//!   configured one, by default the regression on the sampled states: the new local mean
//!   is evaluated at every sampled state, and a network's Jacobian at the mean state
//!   extrapolates to the far ones — on the door (full-state MLP, 5 instances) the targets
//!   then grew each iteration until the fit's error reached 10 (control units²) and no
//!   instance was solved, where the regression kept it at 1e-5.
//! - PI-GPS-W: the same PI2 weights P_{i,t}, but π is regressed directly onto the sampled
//!   controls with those weights; Σ_π is the weighted covariance of u − π_old(x).
//! - REPS: episode weights from the REPS dual on total costs; weighted regression onto the
//!   sampled controls; Σ_π as for PI-GPS-W.

use super::config::{GlobalTargets, Linearization, Scheme};
use super::driver::{IterationStats, Trainer, mean_states};
use super::replay::FitBatch;
use crate::pi2::{feedforward, pi2_update};
use crate::policy::{GlobalPolicy, NoisyGlobal, linearize};
use crate::policy_fit::linearize_on_samples;
use crate::reps::reps_weights;
use crate::samples::sample_with;
use crate::{Condition, Samples, TrajError};
use closedloop_core::{Env, ResolvedCost, SeedSeq};
use nalgebra::{DMatrix, DVector};

/// How an instance's rollouts are weighted for the policy fit.
enum Weighting {
    /// PI2's per-step P_{i,t}, its new local controller and the linearisation it started
    /// from (PI-GPS, PI-GPS-W).
    Pi2(crate::pi2::Pi2Result, crate::Tvlg),
    /// REPS episode weights.
    Episodes(Vec<f64>),
}

/// The instances an iteration draws when the caller gives none: fresh reset seeds.
pub(super) fn fresh_instances(tr: &Trainer) -> Vec<Condition> {
    (0..tr.conditions.len())
        .map(|m| Condition::from_seed(SeedSeq::new(tr.iteration_seed(4)).child(m as u64)))
        .collect()
}

pub(super) fn iterate<E: Env + Send>(
    tr: &mut Trainer,
    envs: &mut [E],
    cost: &ResolvedCost,
    pi: &mut dyn GlobalPolicy,
    instances: Vec<Condition>,
) -> Result<IterationStats, TrajError> {
    let n = tr.config.samples;
    let mut all: Vec<Samples> = Vec::with_capacity(instances.len());
    {
        let noisy = NoisyGlobal::new(pi);
        for (m, cond) in instances.iter().enumerate() {
            let seed = SeedSeq::new(tr.iteration_seed(1)).child(m as u64);
            all.push(sample_with(
                envs,
                &noisy,
                cond,
                n,
                tr.horizon,
                cost,
                seed,
                tr.config.actions,
                tr.config.noise,
            )?);
        }
    }
    tr.samples_total += n * instances.len();
    let du = pi.du();
    let mut batch = FitBatch::default();
    let unit = batch.precision(DMatrix::identity(du, du));
    let mut cov = DMatrix::zeros(du, du);
    let mut cov_weight = 0.0;
    let scheme = tr.config.scheme;
    let mut pi2 = tr.config.pi2;
    pi2.min_variance = tr.config.min_variance;
    for s in &all {
        // REPS weights whole episodes; the PI-GPS schemes need the PI2 step (REPS does not).
        let update = if scheme == Scheme::GlobalReps {
            Weighting::Episodes(reps_weights(&s.totals(), &tr.config.reps).0)
        } else {
            let lin = match tr.config.policy_linearization {
                Linearization::Jacobian => linearize(&*pi, &mean_states(s)),
                Linearization::Regression => linearize_on_samples(&*pi, &s.x, 1.0),
            };
            let ffw = feedforward(&lin, &s.x, &s.u);
            let r = pi2_update(&lin, &ffw, &s.cost_to_go(), None, &pi2);
            Weighting::Pi2(r, lin)
        };
        for i in 0..s.len() {
            for t in 0..tr.horizon {
                let x = &s.x[i][t];
                match (&update, scheme) {
                    (Weighting::Pi2(r, lin), Scheme::GlobalSampling) => {
                        let y = match tr.config.global_targets {
                            GlobalTargets::Linearization => {
                                r.controller.mean_action(t, x.as_slice())
                            }
                            GlobalTargets::PolicyShift => {
                                DVector::from_vec(pi.mean(x.as_slice())) + &r.controller.offsets[t]
                                    - &lin.offsets[t]
                            }
                        };
                        batch.push(x.clone(), y, unit);
                    }
                    _ => {
                        let w = match &update {
                            Weighting::Pi2(r, _) => r.weights[t][i],
                            Weighting::Episodes(e) => e[i],
                        };
                        let d = &s.u[i][t] - DVector::from_vec(pi.mean(x.as_slice()));
                        cov += &d * d.transpose() * w;
                        cov_weight += w;
                        let p = batch.precision(DMatrix::identity(du, du) * w);
                        batch.push(x.clone(), s.u[i][t].clone(), p);
                    }
                }
            }
        }
        if let (Weighting::Pi2(r, _), Scheme::GlobalSampling) = (&update, scheme) {
            for c in r.controller.covs() {
                cov += c;
                cov_weight += 1.0;
            }
        }
    }
    let (keep, seed) = (tr.config.policy_replay, tr.iteration_seed(3));
    let loss = tr.replay.fit(keep, false, pi, batch, seed);
    pi.set_covariance(crate::spd::floor_eigenvalues(
        &(cov / cov_weight.max(1e-300)),
        tr.config.min_variance,
    ));
    tr.policy_fitted = true;
    Ok(tr.stats(&all, cost, Vec::new(), Some(loss)))
}
