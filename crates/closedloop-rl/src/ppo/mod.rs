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
use crate::normalizer::ObsNormalizer;
use crate::rollout::AgentState;
use burn::module::Module;
use burn::optim::grad_clipping::GradientClippingConfig;
use burn::optim::{AdamConfig, ModuleOptimizer};
use burn::tensor::Device;
use closedloop_core::Env;
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_nets::device::seeded;
use closedloop_nets::{Backend, NamedTensors, named_tensors};
use rand_chacha::ChaCha8Rng;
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

/// A PPO learner: the actor-critic, its optimiser, the observation normaliser and the
/// agents' running episodes.
pub struct Ppo {
    config: PpoConfig,
    model: ActorCritic,
    optim: ModuleOptimizer,
    learning_rate: f64,
    normalizer: ObsNormalizer,
    agents: Vec<AgentState>,
    noise_rngs: Vec<ChaCha8Rng>,
    shuffle_rng: ChaCha8Rng,
    device: Device,
    iteration: usize,
    env_steps: usize,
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
        let device = backend.train_device()?;
        let seeds = SeedSeq::new(config.seed);
        let model = seeded(&device, seeds.child(0), || {
            ActorCritic::new(
                obs_dim,
                action_dim,
                &config.hidden,
                config.activation,
                config.init_log_std,
                &device,
            )
        });
        let optim = AdamConfig::new()
            .with_grad_clipping(
                config
                    .max_grad_norm
                    .map(|c| GradientClippingConfig::Norm(c as f32)),
            )
            .init();
        Ok(Self {
            learning_rate: config.learning_rate,
            normalizer: ObsNormalizer::new(obs_dim),
            noise_rngs: (0..config.agents)
                .map(|i| rng_from_seed(seeds.child(100 + i as u64)))
                .collect(),
            shuffle_rng: rng_from_seed(seeds.child(1)),
            agents: Vec::new(),
            config,
            model,
            optim,
            device,
            iteration: 0,
            env_steps: 0,
        })
    }

    /// Replaces the actor-critic and normaliser (warm start from a previous policy,
    /// thesis Sec. 7.4.3).
    pub fn warm_start(&mut self, model: ActorCritic, normalizer: ObsNormalizer) {
        self.model = model.fork(&self.device);
        self.normalizer = normalizer;
    }

    /// One iteration: collect `steps_per_agent` steps on each of `envs` (one env per agent),
    /// then update. On a non-finite update the previous model is kept and the error says at
    /// which iteration it happened.
    pub fn iteration<E: Env + Send>(&mut self, envs: &mut [E]) -> Result<IterationStats, RlError> {
        if envs.len() != self.config.agents {
            return Err(RlError::Config(format!(
                "{} environments for {} agents",
                envs.len(),
                self.config.agents
            )));
        }
        if self.agents.is_empty() {
            self.agents = crate::rollout::start_agents(envs, self.config.seed)?;
        }
        let net = self.model.valid();
        let batch = crate::rollout::collect(
            &net,
            &self.normalizer,
            envs,
            &mut self.agents,
            &mut self.noise_rngs,
            self.config.steps_per_agent,
            self.config.seed,
            (self.config.gamma, self.config.gae_lambda),
        )?;
        self.env_steps += batch.obs.len();
        let (model, stats) = update::update(
            self.model.clone(),
            &mut self.optim,
            &batch,
            &self.config,
            self.learning_rate,
            &mut self.shuffle_rng,
            &self.device,
            self.iteration,
        )?;
        let tensors = named_tensors(&model.valid())?;
        if let Some(name) = tensors
            .iter()
            .find_map(|(n, (_, v))| v.iter().any(|x| !x.is_finite()).then_some(n))
        {
            return Err(RlError::NonFinite {
                what: format!("parameter {name}"),
                iteration: self.iteration,
            });
        }
        self.model = model;
        if self.config.normalize_observations {
            self.normalizer.update(&batch.raw_obs);
        }
        let used_lr = self.learning_rate;
        if let (true, Some(target)) = (self.config.adaptive_lr, self.config.target_kl) {
            if stats.approx_kl > 2.0 * target {
                self.learning_rate = (self.learning_rate / 1.5).max(1e-6);
            } else if stats.approx_kl < 0.5 * target {
                self.learning_rate = (self.learning_rate * 1.5).min(1e-2);
            }
        }
        let episodes = batch.episode_returns.len();
        let out = IterationStats {
            iteration: self.iteration,
            env_steps: self.env_steps,
            episodes,
            mean_return: if episodes > 0 {
                batch.episode_returns.iter().sum::<f64>() / episodes as f64
            } else {
                f64::NAN
            },
            success_rate: if episodes > 0 {
                batch.episode_success.iter().filter(|s| **s).count() as f64 / episodes as f64
            } else {
                f64::NAN
            },
            learning_rate: used_lr,
            update: stats,
        };
        self.iteration += 1;
        Ok(out)
    }

    /// The current actor-critic on the inference device.
    pub fn model(&self) -> ActorCritic {
        self.model.valid()
    }

    /// The observation normaliser.
    pub fn normalizer(&self) -> &ObsNormalizer {
        &self.normalizer
    }

    /// The settings.
    pub fn config(&self) -> &PpoConfig {
        &self.config
    }

    /// The actor-critic's parameters under PyTorch-style names.
    pub fn named_tensors(&self) -> Result<NamedTensors, RlError> {
        Ok(named_tensors(&self.model.valid())?)
    }
}

#[cfg(test)]
mod tests;
