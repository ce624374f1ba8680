//! Policies as SimOpt runs them: a batch of full observations in, a batch of actions out.
//! [`MeanPolicy`] is a trained PPO actor-critic acting with its mean (the deterministic
//! policy is what is deployed on the "real" system and replayed in simulation).

use crate::Sim2RealError;
use closedloop_nets::convert::{matrix, rows};
use closedloop_rl::{ActorCritic, ObsNormalizer};

/// Anything that maps a batch of observations to a batch of actions.
pub trait BatchPolicy {
    /// Actions for `obs` (`[batch][obs_dim]` → `[batch][action_dim]`).
    fn act(&mut self, obs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, Sim2RealError>;
}

/// A PPO/TRPO actor-critic acting with its mean on normalised observations.
pub struct MeanPolicy {
    /// The actor-critic (inference device).
    pub model: ActorCritic,
    /// Its observation normaliser.
    pub normalizer: ObsNormalizer,
}

impl BatchPolicy for MeanPolicy {
    fn act(&mut self, obs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, Sim2RealError> {
        let Some(first) = obs.first() else {
            return Ok(Vec::new());
        };
        let device = self.model.policy.log_std.val().device();
        let normed: Vec<Vec<f64>> = obs.iter().map(|o| self.normalizer.apply(o)).collect();
        let x = matrix(&normed, first.len(), &device)?;
        Ok(rows(self.model.policy.forward(x))?)
    }
}

/// A fixed action for every observation (tests, and "do nothing" baselines).
pub struct ConstantPolicy(pub Vec<f64>);

impl BatchPolicy for ConstantPolicy {
    fn act(&mut self, obs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, Sim2RealError> {
        Ok(vec![self.0.clone(); obs.len()])
    }
}
