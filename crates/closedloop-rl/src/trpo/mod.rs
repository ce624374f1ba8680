//! Trust-region policy optimisation (Schulman et al. 2015) — the GAIL / intention-GAN
//! generator's optimiser in thesis Sec. 6.4: natural-gradient policy steps under a mean-KL
//! bound (conjugate gradient on exact Gaussian Fisher-vector products, backtracking line
//! search), GAE advantages from the same parallel collector as PPO, and a value net fitted by
//! Adam regression on the returns.

mod cg;
mod config;
pub mod flat;
mod step;

pub use cg::conjugate_gradient;
pub use config::TrpoConfig;
pub use step::StepStats;

use crate::RlError;
use crate::agent::ActorCritic;
use crate::normalizer::ObsNormalizer;
use crate::rollout::{AgentState, Batch};
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Int, Tensor, TensorData};
use closedloop_core::Env;
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_nets::convert::{matrix, tensor};
use closedloop_nets::device::seeded;
use closedloop_nets::{Backend, NamedTensors, named_tensors};
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// What one TRPO iteration did and measured.
#[derive(Debug, Clone, Serialize)]
pub struct TrpoStats {
    /// 0-based iteration.
    pub iteration: usize,
    /// Environment steps so far.
    pub env_steps: usize,
    /// Episodes finished in this iteration.
    pub episodes: usize,
    /// Their mean return (NaN when none finished).
    pub mean_return: f64,
    /// Mean value loss of the last regression epoch.
    pub value_loss: f64,
    /// The policy step.
    #[serde(flatten)]
    pub step: StepStats,
}

/// A TRPO learner.
pub struct Trpo {
    config: TrpoConfig,
    model: ActorCritic,
    value_optim: ModuleOptimizer,
    normalizer: ObsNormalizer,
    agents: Vec<AgentState>,
    noise_rngs: Vec<ChaCha8Rng>,
    shuffle_rng: ChaCha8Rng,
    device: Device,
    iteration: usize,
    env_steps: usize,
}

impl Trpo {
    /// A learner for `obs_dim` observations and `action_dim` actions on `backend`.
    pub fn new(
        config: TrpoConfig,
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
        Ok(Self {
            value_optim: AdamConfig::new().init(),
            normalizer: ObsNormalizer::new(obs_dim),
            noise_rngs: (0..config.agents)
                .map(|i| rng_from_seed(seeds.child(100 + i as u64)))
                .collect(),
            shuffle_rng: rng_from_seed(seeds.child(1)),
            agents: Vec::new(),
            config,
            model,
            device,
            iteration: 0,
            env_steps: 0,
        })
    }

    fn fit_value(&mut self, batch: &Batch) -> Result<f64, RlError> {
        let n = batch.obs.len();
        let obs = matrix(&batch.obs, batch.obs[0].len(), &self.device)?;
        let ret: Vec<f32> = batch.returns.iter().map(|&r| r as f32).collect();
        let ret = tensor(ret, [n], &self.device)?;
        let mut order: Vec<usize> = (0..n).collect();
        let mut last = f64::NAN;
        for _ in 0..self.config.value_epochs {
            order.shuffle(&mut self.shuffle_rng);
            let (mut total, mut count) = (0.0, 0.0);
            for chunk in order.chunks(self.config.value_minibatch.min(n)) {
                let idx: Vec<i64> = chunk.iter().map(|&i| i as i64).collect();
                let idx =
                    Tensor::<1, Int>::from_data(TensorData::new(idx, [chunk.len()]), &self.device);
                let o = obs.clone().select(0, idx.clone());
                let r = ret.clone().select(0, idx);
                let loss = (self.model.value.forward(o) - r).square().mean();
                let l = closedloop_nets::convert::values(loss.clone().detach())?[0];
                if !l.is_finite() {
                    return Err(RlError::NonFinite {
                        what: "value loss".into(),
                        iteration: self.iteration,
                    });
                }
                total += f64::from(l) * chunk.len() as f64;
                count += chunk.len() as f64;
                let grads = GradientsParams::from_grads(loss.backward(), &self.model);
                self.model = self.value_optim.step(
                    self.config.value_learning_rate,
                    self.model.clone(),
                    grads,
                );
            }
            last = total / count;
        }
        Ok(last)
    }

    /// One iteration: collect, one policy step, value regression. A non-finite batch or
    /// update leaves the previous model in place and reports the iteration.
    pub fn iteration<E: Env + Send>(&mut self, envs: &mut [E]) -> Result<TrpoStats, RlError> {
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
        let batch = crate::rollout::collect(
            &self.model.valid(),
            &self.normalizer,
            envs,
            &mut self.agents,
            &mut self.noise_rngs,
            self.config.steps_per_agent,
            self.config.seed,
            self.config.discount(),
        )?;
        self.env_steps += batch.obs.len();
        let n = batch.obs.len();
        if batch.advantages.iter().any(|a| !a.is_finite()) {
            return Err(RlError::NonFinite {
                what: "advantages".into(),
                iteration: self.iteration,
            });
        }
        let m = batch.advantages.iter().sum::<f64>() / n as f64;
        let sd = (batch
            .advantages
            .iter()
            .map(|a| (a - m).powi(2))
            .sum::<f64>()
            / n as f64)
            .sqrt();
        let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
        let adv: Vec<f64> = batch
            .advantages
            .iter()
            .map(|a| (a - m) / (sd + 1e-8))
            .collect();
        let data = step::StepData {
            obs: matrix(&batch.obs, batch.obs[0].len(), &self.device)?,
            actions: matrix(&batch.actions, batch.actions[0].len(), &self.device)?,
            advantages: tensor(f32s(&adv), [n], &self.device)?,
            old_log_probs: tensor(f32s(&batch.log_probs), [n], &self.device)?,
        };
        let backup = self.model.clone();
        let (policy, step) = step::policy_step(
            self.model.policy.clone(),
            &data,
            self.config.max_kl,
            self.config.damping,
            self.config.cg_iterations,
            self.config.line_search_steps,
        );
        self.model.policy = policy;
        let value_loss = match self.fit_value(&batch) {
            Ok(l) => l,
            Err(e) => {
                self.model = backup;
                return Err(e);
            }
        };
        if named_tensors(&self.model.valid())?
            .values()
            .any(|(_, v)| v.iter().any(|x| !x.is_finite()))
        {
            self.model = backup;
            return Err(RlError::NonFinite {
                what: "parameters".into(),
                iteration: self.iteration,
            });
        }
        if self.config.normalize_observations {
            self.normalizer.update(&batch.raw_obs);
        }
        let episodes = batch.episode_returns.len();
        let out = TrpoStats {
            iteration: self.iteration,
            env_steps: self.env_steps,
            episodes,
            mean_return: if episodes > 0 {
                batch.episode_returns.iter().sum::<f64>() / episodes as f64
            } else {
                f64::NAN
            },
            value_loss,
            step,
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
    pub fn config(&self) -> &TrpoConfig {
        &self.config
    }

    /// The actor-critic's parameters under PyTorch-style names.
    pub fn named_tensors(&self) -> Result<NamedTensors, RlError> {
        Ok(named_tensors(&self.model.valid())?)
    }
}

#[cfg(test)]
mod tests;
