//! Proximal policy optimisation (Schulman et al. 2017) with many parallel agents, as the
//! thesis runs it for SimOpt (Sec. 7.3.3, Tables A.3–A.4): GAE(γ, λ) advantages, the clipped
//! surrogate, a value loss, an entropy bonus, minibatch epochs with a KL early stop and an
//! optional KL-adaptive step size.
//!
//! Not here: environments (any [`closedloop_core::Env`]), checkpoint files (the CLI writes
//! [`crate::Ppo::named_tensors`] through `closedloop-data`).

mod config;
mod update;

pub use config::PpoConfig;
pub use update::UpdateStats;

use crate::RlError;
use crate::agent::ActorCritic;
use crate::learner::{NetShape, OnPolicy};
use crate::normalizer::ObsNormalizer;
use crate::resume::{self, Snapshot};
use burn::module::Module;
use burn::optim::grad_clipping::GradientClippingConfig;
use burn::optim::{AdamConfig, ModuleOptimizer};
use closedloop_core::Env;
use closedloop_nets::{Backend, NamedTensors};
use serde::Serialize;

/// What one iteration did and measured.
#[derive(Debug, Clone, Serialize)]
pub struct IterationStats {
    /// 0-based iteration.
    pub iteration: usize,
    /// Environment steps so far (all agents).
    pub env_steps: usize,
    /// Episodes finished in this iteration.
    pub episodes: usize,
    /// Mean return of those episodes (NaN when none finished).
    pub mean_return: f64,
    /// Fraction of them whose final state satisfied the success predicate.
    pub success_rate: f64,
    /// Step size used.
    pub learning_rate: f64,
    /// Update statistics.
    #[serde(flatten)]
    pub update: UpdateStats,
}

/// A PPO learner: the shared on-policy state, its optimiser and the current step size.
pub struct Ppo {
    config: PpoConfig,
    core: OnPolicy,
    optim: ModuleOptimizer,
    learning_rate: f64,
    normalizer_frozen: bool,
}

impl Ppo {
    /// A learner for `obs_dim` observations and `action_dim` actions on `backend`.
    pub fn new(
        config: PpoConfig,
        obs_dim: usize,
        action_dim: usize,
        backend: Backend,
    ) -> Result<Self, RlError> {
        config.validate()?;
        let core = OnPolicy::new(
            config.seed,
            config.agents,
            (obs_dim, action_dim),
            NetShape {
                hidden: &config.hidden,
                activation: config.activation,
                init_log_std: config.init_log_std,
            },
            backend,
        )?;
        let optim = AdamConfig::new()
            .with_grad_clipping(
                config
                    .max_grad_norm
                    .map(|c| GradientClippingConfig::Norm(c as f32)),
            )
            .init();
        Ok(Self {
            learning_rate: config.learning_rate,
            config,
            core,
            optim,
            normalizer_frozen: false,
        })
    }

    /// Replaces the actor-critic's parameters and the normaliser with `model`'s (warm start
    /// from a previous policy, thesis Sec. 7.4.3). The values are copied into this learner's
    /// own trainable nets, so `model` may come from [`Ppo::model`] (inference device);
    /// mismatched shapes are an error and leave the learner unchanged.
    ///
    /// The normaliser is frozen from then on: it is part of the warm policy's input map, and
    /// updating its running statistics with observations from a shifted distribution (a
    /// cabinet 22 cm away) changes what every input means at once — measured on `drawer_v1`,
    /// that took a policy opening the drawer 47% of the time to 0% after one update.
    pub fn warm_start(
        &mut self,
        model: &ActorCritic,
        normalizer: ObsNormalizer,
    ) -> Result<(), RlError> {
        let named = closedloop_nets::named_tensors(model)?;
        self.core.model = closedloop_nets::load_named(self.core.model.clone(), &named)?;
        self.core.normalizer = normalizer;
        self.normalizer_frozen = true;
        Ok(())
    }

    /// One iteration: collect `steps_per_agent` steps on each of `envs` (one env per agent),
    /// then update. On a non-finite update the previous model is kept and the error says at
    /// which iteration it happened.
    pub fn iteration<E: Env + Send>(&mut self, envs: &mut [E]) -> Result<IterationStats, RlError> {
        let batch = self.core.collect(
            envs,
            self.config.steps_per_agent,
            (self.config.gamma, self.config.gae_lambda),
        )?;
        let (model, stats) = update::update(
            self.core.model.clone(),
            &mut self.optim,
            &batch,
            &self.config,
            self.learning_rate,
            &mut self.core.shuffle_rng,
            &self.core.device,
            self.core.iteration,
        )?;
        self.core.check_finite(&model)?;
        self.core.model = model;
        if self.config.normalize_observations && !self.normalizer_frozen {
            self.core.normalizer.update(&batch.raw_obs);
        }
        let used_lr = self.learning_rate;
        if let (true, Some(target)) = (self.config.adaptive_lr, self.config.target_kl) {
            if stats.approx_kl > 2.0 * target {
                self.learning_rate = (self.learning_rate / 1.5).max(1e-6);
            } else if stats.approx_kl < 0.5 * target {
                self.learning_rate = (self.learning_rate * 1.5).min(1e-2);
            }
        }
        let out = IterationStats {
            iteration: self.core.iteration,
            env_steps: self.core.env_steps,
            episodes: batch.episode_returns.len(),
            mean_return: batch.mean_return(),
            success_rate: batch.success_rate(),
            learning_rate: used_lr,
            update: stats,
        };
        self.core.iteration += 1;
        Ok(out)
    }

    /// The current actor-critic on the inference device.
    pub fn model(&self) -> ActorCritic {
        self.core.model.valid()
    }

    /// The observation normaliser.
    pub fn normalizer(&self) -> &ObsNormalizer {
        &self.core.normalizer
    }

    /// The settings.
    pub fn config(&self) -> &PpoConfig {
        &self.config
    }

    /// The actor-critic's parameters under PyTorch-style names.
    pub fn named_tensors(&self) -> Result<NamedTensors, RlError> {
        self.core.named_tensors()
    }

    /// The complete state between two iterations (see [`crate::resume`]).
    pub fn snapshot(&self) -> Result<Snapshot, RlError> {
        let mut state = self.core.state();
        state.learning_rate = Some(self.learning_rate);
        state.normalizer_frozen = self.normalizer_frozen;
        Ok(Snapshot {
            state,
            tensors: self.core.named_tensors()?,
            optimizer: resume::optimizer_bytes(&self.optim)?,
        })
    }

    /// Continues from `snap` (a snapshot of a learner with the same settings).
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), RlError> {
        self.core.restore(snap)?;
        self.optim = resume::optimizer_from(self.optim.clone(), &snap.optimizer)?;
        self.learning_rate = snap.state.learning_rate.unwrap_or(self.learning_rate);
        self.normalizer_frozen = snap.state.normalizer_frozen;
        Ok(())
    }
}

#[cfg(test)]
mod tests;
