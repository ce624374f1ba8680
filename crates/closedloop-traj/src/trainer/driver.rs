//! The [`Trainer`]: one iteration of sampling, fitting, local updates and (for the MDGPS
//! scheme) the supervised global-policy step; the global-sampling schemes are in
//! [`super::global`]. Its state serialises so a killed run resumes.

use super::config::{Algo, Linearization, TrainConfig};
use super::local::{LocalState, LocalStats};
use super::mdgps::policy_cost;
use super::{global, local};
use crate::cost::QuadraticCost;
use crate::dynamics::{DynamicsPrior, fit_dynamics};
use crate::policy::{GlobalPolicy, NoisyGlobal, linearize};
use crate::policy_fit::linearize_on_samples;
use crate::samples::sample_with;
use crate::{Condition, NoisyPolicy, Samples, TrajError};
use closedloop_core::{Env, ResolvedCost, SeedSeq};
use nalgebra::DVector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What one iteration did.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IterationStats {
    /// Iteration index (0-based).
    pub iteration: usize,
    /// Rollouts used so far, all conditions.
    pub samples_total: usize,
    /// Mean total cost of this iteration's rollouts, per condition (or instance).
    pub cost: Vec<f64>,
    /// Mean over conditions.
    pub mean_cost: f64,
    /// Mean over rollouts of the task's headline distance at the final state, per
    /// condition (e.g. block to goal; NaN when the cost has no state term).
    pub final_distance: Vec<f64>,
    /// Fraction of this iteration's rollouts that ended in success, per condition (or
    /// instance).
    #[serde(default)]
    pub success_rate: Vec<f64>,
    /// Per-condition local-step diagnostics.
    pub local: Vec<LocalStats>,
    /// Weighted MSE of the global policy's supervised step, if any.
    pub policy_loss: Option<f64>,
}

/// A resumable trajectory-RL run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Trainer {
    /// The run's settings.
    pub config: TrainConfig,
    /// Training conditions (fixed for the local schemes; the count of instances per
    /// iteration for global sampling).
    pub conditions: Vec<Condition>,
    /// Horizon T.
    pub horizon: usize,
    /// Local policies, one per condition.
    pub locals: Vec<LocalState>,
    /// Iterations done.
    pub iteration: usize,
    /// Rollouts used so far.
    pub samples_total: usize,
    /// One entry per iteration.
    pub history: Vec<IterationStats>,
    /// Whether the global policy has been fitted at least once.
    pub policy_fitted: bool,
    /// The earlier fits' data the next policy fit replays ([`TrainConfig::policy_replay`]).
    #[serde(default)]
    pub(super) replay: super::replay::ReplayBuffer,
    /// The dynamics priors: one per condition, or one shared ([`PriorConfig::shared`]).
    #[serde(skip)]
    priors: Vec<DynamicsPrior>,
}

/// The priors a run over `conditions` keeps.
fn new_priors(cfg: &crate::dynamics::PriorConfig, conditions: usize) -> Vec<DynamicsPrior> {
    let n = if cfg.shared { 1 } else { conditions.max(1) };
    (0..n).map(|_| DynamicsPrior::new(*cfg)).collect()
}

impl Trainer {
    /// A run over `conditions` with horizon T, state and action dimensions dx, du; local
    /// controllers start at K = 0, k = `init_action`, C = [`TrainConfig::initial_covariance`].
    pub fn new(
        config: TrainConfig,
        conditions: Vec<Condition>,
        horizon: usize,
        dx: usize,
        init_action: &[f64],
    ) -> Result<Self, TrajError> {
        config.validate()?;
        if conditions.is_empty() {
            return Err(TrajError::Config("at least one condition is needed".into()));
        }
        let cov = config.initial_covariance(init_action.len())?;
        let locals = conditions
            .iter()
            .map(|_| LocalState::new(horizon, dx, init_action, &cov))
            .collect();
        Ok(Self {
            priors: new_priors(&config.prior, conditions.len()),
            config,
            conditions,
            horizon,
            locals,
            iteration: 0,
            samples_total: 0,
            history: Vec::new(),
            policy_fitted: false,
            replay: Default::default(),
        })
    }

    /// A run whose local controllers start as [`TrainConfig::init`] says, around each
    /// condition's initial state `x0[m]` (for [`crate::InitController::Zero`] the states are
    /// not used and the controllers start as in [`Trainer::new`] with zero actions).
    pub fn with_initial_states(
        config: TrainConfig,
        conditions: Vec<Condition>,
        horizon: usize,
        x0: &[Vec<f64>],
        du: usize,
    ) -> Result<Self, TrajError> {
        let dx = x0.first().map_or(0, Vec::len);
        let mut t = Self::new(config, conditions, horizon, dx, &vec![0.0; du])?;
        if let crate::InitController::Lqr(init) = &t.config.init {
            if x0.len() != t.conditions.len() {
                return Err(TrajError::Config(format!(
                    "{} initial states for {} conditions",
                    x0.len(),
                    t.conditions.len()
                )));
            }
            if init.positions.len() != du {
                return Err(TrajError::Config(format!(
                    "init_lqr names {} joints for {du} actions",
                    init.positions.len()
                )));
            }
            for (l, x) in t.locals.iter_mut().zip(x0) {
                l.controller = init.controller(x, horizon, t.config.min_variance)?;
            }
        }
        Ok(t)
    }

    /// Restores cached factors after deserialisation.
    pub fn after_load(&mut self) {
        self.priors = new_priors(&self.config.prior, self.conditions.len());
        for l in &mut self.locals {
            l.controller.refresh();
        }
    }

    /// Runs one iteration; `policy` is required by the schemes that train one.
    pub fn iterate<E: Env + Send>(
        &mut self,
        envs: &mut [E],
        cost: &ResolvedCost,
        policy: Option<&mut dyn GlobalPolicy>,
    ) -> Result<IterationStats, TrajError> {
        let scheme = self.config.scheme;
        if scheme.has_global_policy() && policy.is_none() {
            return Err(TrajError::Config(format!(
                "scheme {scheme:?} needs a global policy"
            )));
        }
        let stats = if scheme.samples_globally() {
            let policy = policy.expect("checked above");
            let instances = global::fresh_instances(self);
            global::iterate(self, envs, cost, policy, instances)?
        } else {
            self.iterate_local(envs, cost, policy)?
        };
        self.iteration += 1;
        self.history.push(stats.clone());
        Ok(stats)
    }

    /// One global-sampling iteration on caller-chosen instances (e.g. a curriculum that
    /// widens the instance distribution, thesis Sec. 2.5.3) instead of fresh reset seeds.
    pub fn iterate_on_instances<E: Env + Send>(
        &mut self,
        envs: &mut [E],
        cost: &ResolvedCost,
        policy: &mut dyn GlobalPolicy,
        instances: Vec<Condition>,
    ) -> Result<IterationStats, TrajError> {
        if !self.config.scheme.samples_globally() {
            return Err(TrajError::Config(format!(
                "scheme {:?} samples fixed conditions, not instances",
                self.config.scheme
            )));
        }
        if instances.is_empty() {
            return Err(TrajError::Config("no instances to sample".into()));
        }
        let stats = global::iterate(self, envs, cost, policy, instances)?;
        self.iteration += 1;
        self.history.push(stats.clone());
        Ok(stats)
    }

    /// The reset seeds of the instances the next global-sampling iteration would draw.
    pub fn next_fresh_instances(&self) -> Vec<Condition> {
        global::fresh_instances(self)
    }

    pub(super) fn iteration_seed(&self, stream: u64) -> u64 {
        SeedSeq::new(self.config.seed).child((self.iteration as u64) << 8 | stream)
    }

    fn iterate_local<E: Env + Send>(
        &mut self,
        envs: &mut [E],
        cost: &ResolvedCost,
        mut policy: Option<&mut dyn GlobalPolicy>,
    ) -> Result<IterationStats, TrajError> {
        let n = self.config.samples;
        let on_policy = self.config.sample_on_policy && self.policy_fitted;
        let mut all = Vec::with_capacity(self.conditions.len());
        for (m, cond) in self.conditions.iter().enumerate() {
            let seed = SeedSeq::new(self.iteration_seed(1)).child(m as u64);
            let global;
            let sampler: &dyn NoisyPolicy = match policy.as_deref() {
                Some(pi) if on_policy => {
                    global = NoisyGlobal::new(pi);
                    &global
                }
                _ => &self.locals[m].controller,
            };
            all.push(sample_with(
                envs,
                sampler,
                cond,
                n,
                self.horizon,
                cost,
                seed,
                self.config.actions,
                self.config.noise,
            )?);
        }
        self.samples_total += n * self.conditions.len();
        let needs_model = self.config.algo != Algo::Pi2;
        if needs_model {
            let seed = self.iteration_seed(2);
            if self.config.prior.shared {
                self.priors[0].update(&all.iter().collect::<Vec<_>>(), seed);
            } else {
                self.priors
                    .par_iter_mut()
                    .zip(&all)
                    .enumerate()
                    .for_each(|(m, (p, s))| p.update(&[s], SeedSeq::new(seed).child(m as u64)));
            }
        }
        // Per condition: the fitted model, the cost expansion, and (after the policy's first
        // fit) its linearisation the step is bounded against.
        let mut models = Vec::with_capacity(all.len());
        for (m, s) in all.iter().enumerate() {
            let prior = &self.priors[if self.config.prior.shared { 0 } else { m }];
            let d = fit_dynamics(s, needs_model.then_some(prior), &self.config.dynamics);
            let q = if needs_model {
                QuadraticCost::from_samples(cost, s)
            } else {
                QuadraticCost {
                    cm: vec![],
                    cv: vec![],
                    cc: vec![],
                }
            };
            let (reference, extra) = match policy.as_deref() {
                Some(pi) if self.policy_fitted => {
                    let lin = match self.config.policy_linearization {
                        Linearization::Jacobian => linearize(pi, &mean_states(s)),
                        Linearization::Regression => linearize_on_samples(pi, &s.x, 1.0),
                    };
                    let extra = (self.config.algo == Algo::Pi2)
                        .then(|| policy_cost(pi, s, self.config.policy_cost_weight));
                    (Some(lin), extra)
                }
                _ => (None, None),
            };
            models.push((d, q, reference, extra));
        }
        if local::shared_mdgps_step(&self.config) {
            self.adapt_shared_step(&models);
        }
        let mut local_stats = Vec::with_capacity(all.len());
        for (m, (s, (d, q, reference, extra))) in all.iter().zip(&models).enumerate() {
            // On-policy, the policy's linearisation on these samples is what drew them.
            let sampler = reference.as_ref().filter(|_| on_policy);
            local_stats.push(self.locals[m].update(
                &self.config,
                s,
                d,
                q,
                reference.as_ref(),
                sampler,
                extra.as_deref(),
            ));
        }
        let policy_loss = match policy.as_deref_mut() {
            Some(pi) => {
                let loss = self.fit_policy_to_locals(pi, &all);
                self.policy_fitted = true;
                Some(loss)
            }
            None => None,
        };
        Ok(self.stats(&all, cost, local_stats, policy_loss))
    }

    /// The statistics of an iteration that sampled `all`.
    pub(super) fn stats(
        &self,
        all: &[Samples],
        cost: &ResolvedCost,
        local: Vec<LocalStats>,
        policy_loss: Option<f64>,
    ) -> IterationStats {
        let costs: Vec<f64> = all.iter().map(Samples::mean_total).collect();
        IterationStats {
            iteration: self.iteration,
            samples_total: self.samples_total,
            final_distance: all.iter().map(|s| final_distance(s, cost)).collect(),
            success_rate: all
                .iter()
                .map(|s| {
                    s.success.iter().filter(|&&b| b).count() as f64 / s.success.len().max(1) as f64
                })
                .collect(),
            mean_cost: local::mean(&costs),
            cost: costs,
            local,
            policy_loss,
        }
    }
}

/// Mean over rollouts of `cost.distance` at the final state.
pub(crate) fn final_distance(s: &Samples, cost: &ResolvedCost) -> f64 {
    let d: Vec<f64> =
        s.x.iter()
            .map(|xs| {
                xs.last()
                    .and_then(|x| cost.distance(x.as_slice()))
                    .unwrap_or(f64::NAN)
            })
            .collect();
    local::mean(&d)
}

/// Mean state per step, x̄_0..x̄_{T−1}.
pub(crate) fn mean_states(s: &Samples) -> Vec<DVector<f64>> {
    (0..s.horizon())
        .map(|t| {
            let mut m = DVector::zeros(s.dx());
            for i in 0..s.len() {
                m += &s.x[i][t];
            }
            m / s.len().max(1) as f64
        })
        .collect()
}
