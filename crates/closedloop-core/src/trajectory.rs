//! Recorded rollouts: what an episode observed, did and earned.

use crate::error::CoreError;
use crate::{Env, Outcome, StepInfo};
use serde::{Deserialize, Serialize};

/// One episode: T actions, T+1 observations (the last one after the final step).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Seed the episode was reset with.
    pub seed: u64,
    /// Observations `o_0 .. o_T`.
    pub observations: Vec<Vec<f64>>,
    /// Actions `a_0 .. a_{T-1}` as applied (after clipping to the action space).
    pub actions: Vec<Vec<f64>>,
    /// Rewards `r_0 .. r_{T-1}`.
    pub rewards: Vec<f64>,
    /// Per-step info.
    pub infos: Vec<StepInfo>,
    /// How the episode ended.
    pub outcome: Outcome,
}

impl Trajectory {
    /// Number of steps.
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    /// Whether no step was taken.
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }

    /// Sum of rewards.
    pub fn total_reward(&self) -> f64 {
        self.rewards.iter().sum()
    }

    /// Whether the success predicate held at the last step.
    pub fn success(&self) -> bool {
        self.infos.last().is_some_and(|i| i.success)
    }
}

/// Anything that maps an observation to an action; `t` is the step index in the episode.
pub trait Policy {
    /// The action for observation `obs` at step `t`.
    fn act(&mut self, obs: &[f64], t: usize) -> Vec<f64>;
}

impl<F: FnMut(&[f64], usize) -> Vec<f64>> Policy for F {
    fn act(&mut self, obs: &[f64], t: usize) -> Vec<f64> {
        self(obs, t)
    }
}

/// Runs episodes of a policy in an environment.
pub struct Rollout;

impl Rollout {
    /// Runs one episode from `reset(seed)` until it ends or `max_steps` (default: the spec's
    /// limit) is reached.
    pub fn run<E: Env + ?Sized, P: Policy + ?Sized>(
        env: &mut E,
        policy: &mut P,
        seed: u64,
        max_steps: Option<usize>,
    ) -> Result<Trajectory, CoreError> {
        let limit = max_steps.unwrap_or(env.spec().max_episode_steps);
        let action_space = env.spec().action.clone();
        let mut obs = env.reset(seed)?;
        let mut traj = Trajectory {
            seed,
            observations: vec![obs.clone()],
            actions: Vec::with_capacity(limit),
            rewards: Vec::with_capacity(limit),
            infos: Vec::with_capacity(limit),
            outcome: Outcome::Running,
        };
        for t in 0..limit {
            let mut action = policy.act(&obs, t);
            let step = env.step(&action)?;
            action_space.clip(&mut action);
            obs = step.obs;
            traj.observations.push(obs.clone());
            traj.actions.push(action);
            traj.rewards.push(step.reward);
            traj.infos.push(step.info);
            traj.outcome = step.outcome;
            if step.outcome.is_done() {
                break;
            }
        }
        if traj.outcome == Outcome::Running {
            traj.outcome = Outcome::Truncated;
        }
        Ok(traj)
    }
}
