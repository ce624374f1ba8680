//! TRPO settings.

use closedloop_nets::Activation;
use serde::{Deserialize, Serialize};

/// Settings of [`super::Trpo`] (defaults after Schulman et al. 2015 / 2016's MuJoCo runs,
/// CPU-sized).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrpoConfig {
    /// Parallel agents (environments).
    pub agents: usize,
    /// Steps each agent collects per iteration.
    pub steps_per_agent: usize,
    /// Discount γ.
    pub gamma: f64,
    /// GAE λ.
    pub gae_lambda: f64,
    /// KL bound δ of each policy step (mean KL over the batch's states).
    pub max_kl: f64,
    /// Damping added to the Fisher-vector products.
    pub damping: f64,
    /// Conjugate-gradient iterations.
    pub cg_iterations: usize,
    /// Backtracking line-search steps (each halves the step).
    pub line_search_steps: usize,
    /// Adam step size of the value net.
    pub value_learning_rate: f64,
    /// Epochs of value regression per iteration.
    pub value_epochs: usize,
    /// Minibatch size of the value regression.
    pub value_minibatch: usize,
    /// Normalise observations with running statistics.
    pub normalize_observations: bool,
    /// Hidden widths of the policy and value nets.
    pub hidden: Vec<usize>,
    /// Hidden nonlinearity.
    pub activation: Activation,
    /// Initial log standard deviation of the policy.
    pub init_log_std: f64,
    /// Seed of parameter init, exploration noise, minibatch order and resets.
    pub seed: u64,
}

impl Default for TrpoConfig {
    fn default() -> Self {
        Self {
            agents: 8,
            steps_per_agent: 256,
            gamma: 0.99,
            gae_lambda: 0.97,
            max_kl: 0.01,
            damping: 0.1,
            cg_iterations: 10,
            line_search_steps: 10,
            value_learning_rate: 1e-3,
            value_epochs: 5,
            value_minibatch: 64,
            normalize_observations: true,
            hidden: vec![64, 64],
            activation: Activation::Tanh,
            init_log_std: -0.5,
            seed: 0,
        }
    }
}

impl TrpoConfig {
    /// Checks the settings; the error names the first bad one.
    pub fn validate(&self) -> Result<(), crate::RlError> {
        let bad = |m: &str| Err(crate::RlError::Config(m.to_string()));
        if self.agents == 0 || self.steps_per_agent == 0 || self.value_minibatch == 0 {
            return bad("agents, steps_per_agent and value_minibatch must be ≥ 1");
        }
        if !(self.max_kl > 0.0 && self.damping >= 0.0 && self.value_learning_rate > 0.0) {
            return bad("max_kl and value_learning_rate must be > 0, damping ≥ 0");
        }
        if !(0.0..=1.0).contains(&self.gamma) || !(0.0..=1.0).contains(&self.gae_lambda) {
            return bad("gamma and gae_lambda must lie in [0, 1]");
        }
        Ok(())
    }

    /// The PPO-shaped view the shared rollout collector needs.
    pub(crate) fn discount(&self) -> (f64, f64) {
        (self.gamma, self.gae_lambda)
    }
}
