//! The experts of chapter 6 (thesis Sec. 6.6): one policy per skill, trained by PPO or
//! TRPO on the task's own reward for that skill — the reacher's distance to target j, the
//! walker's running speed — and then rolled out into demonstrations (`demos`). It trains
//! nothing adversarial and writes no files.

use crate::ImitationError;
use closedloop_core::Env;
use closedloop_nets::Backend;
use closedloop_rl::{EngineStats, OnPolicy, OnPolicyConfig, Policy, PpoConfig};
use serde::{Deserialize, Serialize};

/// How an expert is trained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExpertTraining {
    /// Iterations of the optimiser.
    pub iterations: usize,
    /// The optimiser and its settings (its `agents` is set to the number of tasks).
    pub optimiser: OnPolicyConfig,
}

/// PPO for chapter 6's 50-step reaching, for its experts and generators alike. γ = 0.9:
/// with 0.99, 100 iterations of 8 × 250 steps reached 5 of 50 test targets of the
/// two-target reacher; with 0.9, 40 of 50 (150 iterations: 48 of 50; four targets, 250
/// iterations: 50 of 50).
pub fn short_horizon_ppo() -> PpoConfig {
    PpoConfig {
        steps_per_agent: 250,
        learning_rate: 1e-3,
        gamma: 0.9,
        ..PpoConfig::default()
    }
}

/// PPO for the walker's 1000-step locomotion, for its experts and generators: γ = 0.99
/// (the reacher's 0.9 sees 10 steps, 0.08 s, ahead — too short to learn a gait), step
/// size 3·10⁻⁴, 256 steps per agent and iteration.
pub fn locomotion_ppo() -> PpoConfig {
    PpoConfig {
        steps_per_agent: 256,
        learning_rate: 3e-4,
        gamma: 0.99,
        ..PpoConfig::default()
    }
}

/// PPO for the gripper-pusher's 100-step grasping and pushing, for its experts and
/// generators: γ = 0.95 (20 steps, 1 s, ahead: an approach round the block takes about
/// that), step size 10⁻³, 250 steps per agent and iteration.
pub fn manipulation_ppo() -> PpoConfig {
    PpoConfig {
        steps_per_agent: 250,
        learning_rate: 1e-3,
        gamma: 0.95,
        ..PpoConfig::default()
    }
}

impl ExpertTraining {
    /// The gripper-pusher's experts: [`manipulation_ppo`] for 300 iterations.
    pub fn manipulation() -> Self {
        Self {
            iterations: 300,
            optimiser: OnPolicyConfig::Ppo(manipulation_ppo()),
        }
    }

    /// The walker's experts: [`locomotion_ppo`] for 500 iterations (2 M steps with 16
    /// agents).
    pub fn locomotion() -> Self {
        Self {
            iterations: 500,
            optimiser: OnPolicyConfig::Ppo(locomotion_ppo()),
        }
    }
}

impl Default for ExpertTraining {
    fn default() -> Self {
        Self {
            iterations: 200,
            optimiser: OnPolicyConfig::Ppo(short_horizon_ppo()),
        }
    }
}

/// Trains an expert on `tasks` (one per agent, each rewarding the skill); returns its
/// policy and the per-iteration log.
pub fn train_expert<E: Env + Send>(
    mut tasks: Vec<E>,
    config: &ExpertTraining,
    progress: &mut dyn FnMut(&EngineStats),
) -> Result<(Policy, Vec<EngineStats>), ImitationError> {
    let first = tasks
        .first()
        .ok_or_else(|| ImitationError::Config("no task to train the expert on".into()))?;
    let (obs_dim, action_dim) = (first.spec().observation.dim(), first.spec().action.dim());
    let mut learner = OnPolicy::new(
        &config.optimiser.with_agents(tasks.len()),
        obs_dim,
        action_dim,
        Backend::Flex,
    )?;
    let mut log = Vec::with_capacity(config.iterations);
    for _ in 0..config.iterations {
        let s = learner.iteration(&mut tasks)?;
        progress(&s);
        log.push(s);
    }
    Ok((learner.policy(), log))
}
