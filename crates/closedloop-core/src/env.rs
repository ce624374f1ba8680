//! The environment contract (Gymnasium's, as Rust types).
//!
//! An episode is `reset(seed)` followed by `step(action)` until the outcome is `Terminated`
//! (the task reached a terminal state) or `Truncated` (the time limit). Actions outside the
//! action space's bounds are clipped by the environment; actions of the wrong length or with
//! non-finite values are errors. `get_state`/`set_state` save and restore the full simulator
//! state, which trajectory optimisers and open-loop replay need.

use crate::{BoxSpace, CoreError};
use serde::{Deserialize, Serialize};

/// Static description of an environment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvSpec {
    /// Task name, e.g. `reacher_v1`.
    pub name: String,
    /// Observation space.
    pub observation: BoxSpace,
    /// Action space.
    pub action: BoxSpace,
    /// Control period in seconds (simulator timestep × frame skip).
    pub dt_s: f64,
    /// Episode length after which `step` reports `Truncated`.
    pub max_episode_steps: usize,
}

/// How an episode stands after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Outcome {
    /// The episode goes on.
    Running,
    /// The task reached a terminal state (success or failure).
    Terminated,
    /// The time limit was reached.
    Truncated,
}

impl Outcome {
    /// Whether the episode is over.
    pub fn is_done(self) -> bool {
        self != Outcome::Running
    }
}

/// Per-step information: named reward terms and the task's success predicate.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StepInfo {
    /// Named terms whose sum is the reward, e.g. `("distance", -0.3)`.
    pub reward_terms: Vec<(String, f64)>,
    /// Whether the task's success predicate holds after this step.
    pub success: bool,
}

/// The result of one `step`.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Observation after the step.
    pub obs: Vec<f64>,
    /// Reward of the step (sum of `info.reward_terms`).
    pub reward: f64,
    /// Whether the episode goes on.
    pub outcome: Outcome,
    /// Named reward terms and success.
    pub info: StepInfo,
}

/// A full, restorable simulator state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvState {
    /// Flattened simulator state (for MuJoCo: time, qpos, qvel, act, ...).
    pub values: Vec<f64>,
    /// Steps taken in the current episode.
    pub step_index: usize,
}

impl EnvState {
    /// This state with a wrapper's own episode values (e.g. targets drawn at the reset)
    /// appended, so that restoring it restores the wrapper too.
    pub fn with_extra(mut self, extra: &[f64]) -> Self {
        self.values.extend_from_slice(extra);
        self
    }

    /// The inner state and the last `n` values a wrapper appended with
    /// [`EnvState::with_extra`].
    pub fn split_extra(&self, n: usize) -> Result<(EnvState, &[f64]), CoreError> {
        let cut = self
            .values
            .len()
            .checked_sub(n)
            .ok_or(CoreError::StateDim {
                expected: n,
                got: self.values.len(),
            })?;
        Ok((
            EnvState {
                values: self.values[..cut].to_vec(),
                step_index: self.step_index,
            },
            &self.values[cut..],
        ))
    }
}

/// A reinforcement-learning environment.
pub trait Env {
    /// Static description: spaces, control period, time limit.
    fn spec(&self) -> &EnvSpec;

    /// Starts a new episode drawn from the task's reset distribution with `seed`.
    /// The same seed gives the same initial observation.
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError>;

    /// Applies `action` for one control period.
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError>;

    /// The full simulator state.
    fn get_state(&self) -> EnvState;

    /// Restores a state returned by [`Env::get_state`] of the same environment.
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError>;

    /// The current observation, without stepping.
    fn observe(&self) -> Vec<f64>;
}

/// Validates an action against the action space: length and finiteness. Bounds are clipped
/// by the caller.
pub fn validate_action(space: &BoxSpace, action: &[f64]) -> Result<(), CoreError> {
    if action.len() != space.dim() {
        return Err(CoreError::ActionDim {
            expected: space.dim(),
            got: action.len(),
        });
    }
    if let Some((index, value)) = action.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(CoreError::ActionNotFinite {
            index,
            name: space.names[index].clone(),
            value: *value,
        });
    }
    Ok(())
}
