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
use crate::learner::{NetShape, OnPolicy};
use crate::normalizer::ObsNormalizer;
use crate::resume::{self, Snapshot};
use crate::rollout::Batch;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Int, Tensor, TensorData};
use closedloop_core::Env;
use closedloop_nets::convert::{matrix, tensor};
use closedloop_nets::{Backend, NamedTensors};
use rand::seq::SliceRandom;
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

/// A TRPO learner: the shared on-policy state and the value net's optimiser.
pub struct Trpo {
    config: TrpoConfig,
    core: OnPolicy,
    value_optim: ModuleOptimizer,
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
        Ok(Self {
            value_optim: AdamConfig::new().init(),
            config,
            core,
        })
    }

    fn fit_value(&mut self, batch: &Batch) -> Result<f64, RlError> {
        let n = batch.obs.len();
        let obs = matrix(&batch.obs, batch.obs[0].len(), &self.core.device)?;
        let ret: Vec<f32> = batch.returns.iter().map(|&r| r as f32).collect();
        let ret = tensor(ret, [n], &self.core.device)?;
        let mut order: Vec<usize> = (0..n).collect();
        let mut last = f64::NAN;
        for _ in 0..self.config.value_epochs {
            order.shuffle(&mut self.core.shuffle_rng);
            let (mut total, mut count) = (0.0, 0.0);
            for chunk in order.chunks(self.config.value_minibatch.min(n)) {
                let idx: Vec<i64> = chunk.iter().map(|&i| i as i64).collect();
                let idx = Tensor::<1, Int>::from_data(
                    TensorData::new(idx, [chunk.len()]),
                    &self.core.device,
                );
                let o = obs.clone().select(0, idx.clone());
                let r = ret.clone().select(0, idx);
                let loss = (self.core.model.value.forward(o) - r).square().mean();
                let l = closedloop_nets::convert::values(loss.clone().detach())?[0];
                if !l.is_finite() {
                    return Err(RlError::NonFinite {
                        what: "value loss".into(),
                        iteration: self.core.iteration,
                    });
                }
                total += f64::from(l) * chunk.len() as f64;
                count += chunk.len() as f64;
                let grads = GradientsParams::from_grads(loss.backward(), &self.core.model);
                self.core.model = self.value_optim.step(
                    self.config.value_learning_rate,
                    self.core.model.clone(),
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
        let batch = self
            .core
            .collect(envs, self.config.steps_per_agent, self.config.discount())?;
        let n = batch.obs.len();
        if batch.advantages.iter().any(|a| !a.is_finite()) {
            return Err(RlError::NonFinite {
                what: "advantages".into(),
                iteration: self.core.iteration,
            });
        }
        let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
        let device = &self.core.device;
        let data = step::StepData {
            obs: matrix(&batch.obs, batch.obs[0].len(), device)?,
            actions: matrix(&batch.actions, batch.actions[0].len(), device)?,
            advantages: tensor(f32s(&batch.normalized_advantages()), [n], device)?,
            old_log_probs: tensor(f32s(&batch.log_probs), [n], device)?,
        };
        let backup = self.core.model.clone();
        let (policy, step) = step::policy_step(
            self.core.model.policy.clone(),
            &data,
            self.config.max_kl,
            self.config.damping,
            self.config.cg_iterations,
            self.config.line_search_steps,
        );
        self.core.model.policy = policy;
        let checked = self
            .fit_value(&batch)
            .and_then(|l| self.core.check_finite(&self.core.model).map(|()| l));
        let value_loss = match checked {
            Ok(l) => l,
            Err(e) => {
                self.core.model = backup;
                return Err(e);
            }
        };
        if self.config.normalize_observations {
            self.core.normalizer.update(&batch.raw_obs);
        }
        let out = TrpoStats {
            iteration: self.core.iteration,
            env_steps: self.core.env_steps,
            episodes: batch.episode_returns.len(),
            mean_return: batch.mean_return(),
            value_loss,
            step,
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
    pub fn config(&self) -> &TrpoConfig {
        &self.config
    }

    /// The actor-critic's parameters under PyTorch-style names.
    pub fn named_tensors(&self) -> Result<NamedTensors, RlError> {
        self.core.named_tensors()
    }

    /// The complete state between two iterations (see [`crate::resume`]).
    pub fn snapshot(&self) -> Result<Snapshot, RlError> {
        Ok(Snapshot {
            state: self.core.state(),
            tensors: self.core.named_tensors()?,
            optimizer: resume::optimizer_bytes(&self.value_optim)?,
        })
    }

    /// Continues from `snap` (a snapshot of a learner with the same settings).
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), RlError> {
        self.core.restore(snap)?;
        self.value_optim = resume::optimizer_from(self.value_optim.clone(), &snap.optimizer)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests;
