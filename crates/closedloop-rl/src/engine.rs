//! Either policy-gradient engine behind one interface, for the callers that let the user
//! choose: the CLI's `train ppo|trpo` and the intention GAN's generator (thesis Sec. 6.4
//! uses TRPO; PPO is the faster option here). [`OnPolicyConfig`] is the choice with its
//! settings, [`OnPolicy`] the learner, [`EngineStats`] the part of an iteration's report
//! both engines share (the full report is kept as JSON). [`Policy`] is a trained
//! actor-critic with its normaliser, acting by its mean. It adds no algorithm.

use crate::agent::ActorCritic;
use crate::normalizer::ObsNormalizer;
use crate::{Ppo, PpoConfig, RlError, Trpo, TrpoConfig};
use closedloop_core::Env;
use closedloop_nets::{Backend, NamedTensors};
use serde::{Deserialize, Serialize};

/// Which engine, with its settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "algo", rename_all = "lowercase")]
pub enum OnPolicyConfig {
    /// PPO.
    Ppo(PpoConfig),
    /// TRPO.
    Trpo(TrpoConfig),
}

impl Default for OnPolicyConfig {
    fn default() -> Self {
        Self::Ppo(PpoConfig::default())
    }
}

impl OnPolicyConfig {
    /// `ppo` or `trpo`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Ppo(_) => "ppo",
            Self::Trpo(_) => "trpo",
        }
    }

    /// Parallel agents.
    pub fn agents(&self) -> usize {
        match self {
            Self::Ppo(c) => c.agents,
            Self::Trpo(c) => c.agents,
        }
    }

    /// The same settings with `agents` agents.
    pub fn with_agents(&self, agents: usize) -> Self {
        match self {
            Self::Ppo(c) => Self::Ppo(PpoConfig {
                agents,
                ..c.clone()
            }),
            Self::Trpo(c) => Self::Trpo(TrpoConfig {
                agents,
                ..c.clone()
            }),
        }
    }

    /// The engine's own settings as JSON, without the `algo` tag (the shape checkpoints'
    /// `train` field holds).
    pub fn settings_json(&self) -> serde_json::Value {
        match self {
            Self::Ppo(c) => serde_json::to_value(c),
            Self::Trpo(c) => serde_json::to_value(c),
        }
        .unwrap_or_default()
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), RlError> {
        match self {
            Self::Ppo(c) => c.validate(),
            Self::Trpo(c) => c.validate(),
        }
    }
}

/// What both engines report of an iteration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineStats {
    /// 0-based iteration.
    pub iteration: usize,
    /// Environment steps so far.
    pub env_steps: usize,
    /// Episodes finished in this iteration's batch.
    pub episodes: usize,
    /// Their mean undiscounted return (NaN when none finished).
    pub mean_return: f64,
    /// The policy change's mean KL (PPO: approximate; TRPO: the accepted step's).
    pub kl: f64,
    /// The engine's own full report.
    pub detail: serde_json::Value,
}

/// A learner of either engine.
pub enum OnPolicy {
    /// PPO.
    Ppo(Box<Ppo>),
    /// TRPO.
    Trpo(Box<Trpo>),
}

impl OnPolicy {
    /// A learner for `obs_dim` observations and `action_dim` actions.
    pub fn new(
        config: &OnPolicyConfig,
        obs_dim: usize,
        action_dim: usize,
        backend: Backend,
    ) -> Result<Self, RlError> {
        Ok(match config {
            OnPolicyConfig::Ppo(c) => {
                Self::Ppo(Box::new(Ppo::new(c.clone(), obs_dim, action_dim, backend)?))
            }
            OnPolicyConfig::Trpo(c) => Self::Trpo(Box::new(Trpo::new(
                c.clone(),
                obs_dim,
                action_dim,
                backend,
            )?)),
        })
    }

    /// The settings.
    pub fn config(&self) -> OnPolicyConfig {
        match self {
            Self::Ppo(p) => OnPolicyConfig::Ppo(p.config().clone()),
            Self::Trpo(t) => OnPolicyConfig::Trpo(t.config().clone()),
        }
    }

    /// One collection and update on `envs` (one per agent).
    pub fn iteration<E: Env + Send>(&mut self, envs: &mut [E]) -> Result<EngineStats, RlError> {
        Ok(match self {
            Self::Ppo(p) => {
                let s = p.iteration(envs)?;
                EngineStats {
                    iteration: s.iteration,
                    env_steps: s.env_steps,
                    episodes: s.episodes,
                    mean_return: s.mean_return,
                    kl: s.update.approx_kl,
                    detail: serde_json::to_value(&s).unwrap_or_default(),
                }
            }
            Self::Trpo(t) => {
                let s = t.iteration(envs)?;
                EngineStats {
                    iteration: s.iteration,
                    env_steps: s.env_steps,
                    episodes: s.episodes,
                    mean_return: s.mean_return,
                    kl: s.step.kl,
                    detail: serde_json::to_value(&s).unwrap_or_default(),
                }
            }
        })
    }

    /// The current actor-critic on the inference device.
    pub fn model(&self) -> ActorCritic {
        match self {
            Self::Ppo(p) => p.model(),
            Self::Trpo(t) => t.model(),
        }
    }

    /// The observation normaliser.
    pub fn normalizer(&self) -> &ObsNormalizer {
        match self {
            Self::Ppo(p) => p.normalizer(),
            Self::Trpo(t) => t.normalizer(),
        }
    }

    /// The actor-critic's parameters under PyTorch-style names.
    pub fn named_tensors(&self) -> Result<NamedTensors, RlError> {
        match self {
            Self::Ppo(p) => p.named_tensors(),
            Self::Trpo(t) => t.named_tensors(),
        }
    }

    /// The complete state between two iterations (see [`crate::resume`]).
    pub fn snapshot(&self) -> Result<crate::resume::Snapshot, RlError> {
        match self {
            Self::Ppo(p) => p.snapshot(),
            Self::Trpo(t) => t.snapshot(),
        }
    }

    /// Continues from a snapshot of a learner with the same settings.
    pub fn restore(&mut self, snap: &crate::resume::Snapshot) -> Result<(), RlError> {
        match self {
            Self::Ppo(p) => p.restore(snap),
            Self::Trpo(t) => t.restore(snap),
        }
    }

    /// The current policy, detached from training.
    pub fn policy(&self) -> Policy {
        Policy {
            model: self.model(),
            normalizer: self.normalizer().clone(),
        }
    }
}

/// A trained actor-critic with its observation normaliser.
#[derive(Debug, Clone)]
pub struct Policy {
    /// The nets (inference device).
    pub model: ActorCritic,
    /// The normaliser of its inputs.
    pub normalizer: ObsNormalizer,
}

impl Policy {
    /// Its mean action at raw observation `obs`.
    pub fn act(&self, obs: &[f64]) -> Result<Vec<f64>, RlError> {
        crate::eval::act(&self.model, &self.normalizer, obs)
    }

    /// The standard deviation of its exploration noise per action dimension.
    pub fn std(&self) -> Result<Vec<f64>, RlError> {
        let v = closedloop_nets::convert::values(self.model.policy.log_std.val())?;
        Ok(v.iter().map(|l| f64::from(*l).exp()).collect())
    }

    /// Its input width.
    pub fn obs_dim(&self) -> usize {
        self.normalizer.mean.len()
    }
}
