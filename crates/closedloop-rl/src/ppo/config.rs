//! PPO settings, with the thesis' Tables A.3 / A.4 as presets.

use closedloop_nets::Activation;
use serde::{Deserialize, Serialize};

/// Settings of [`super::Ppo`]. Defaults are a CPU-sized run; [`PpoConfig::drawer`] and
/// [`PpoConfig::peg`] are the thesis' SimOpt settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PpoConfig {
    /// Parallel agents (environments).
    pub agents: usize,
    /// Steps each agent collects per iteration ("timesteps per batch").
    pub steps_per_agent: usize,
    /// Optimisation epochs over each batch.
    pub epochs: usize,
    /// Minibatch size per agent (minibatch = agents × this).
    pub minibatch_per_agent: usize,
    /// Discount γ.
    pub gamma: f64,
    /// GAE λ.
    pub gae_lambda: f64,
    /// Clip parameter ε of the ratio.
    pub clip: f64,
    /// Adam step size.
    pub learning_rate: f64,
    /// Weight of the value loss.
    pub value_coef: f64,
    /// Weight of the entropy bonus.
    pub entropy_coef: f64,
    /// Per-parameter gradient-norm clip (None: no clipping).
    pub max_grad_norm: Option<f64>,
    /// Desired KL step: epochs stop early when the mean KL of the batch exceeds 1.5× this,
    /// and with `adaptive_lr` the step size is divided (multiplied) by 1.5 when the KL was
    /// above 2× (below ½×) this.
    pub target_kl: Option<f64>,
    /// Adapt the step size to the KL (Liang et al. 2018's parallel PPO, as in the thesis).
    pub adaptive_lr: bool,
    /// Normalise advantages over each batch.
    pub normalize_advantages: bool,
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

impl Default for PpoConfig {
    fn default() -> Self {
        Self {
            agents: 8,
            steps_per_agent: 256,
            epochs: 10,
            minibatch_per_agent: 8,
            gamma: 0.99,
            gae_lambda: 0.95,
            clip: 0.2,
            learning_rate: 3e-4,
            value_coef: 0.5,
            entropy_coef: 0.0,
            max_grad_norm: Some(0.5),
            target_kl: Some(0.01),
            adaptive_lr: false,
            normalize_advantages: true,
            normalize_observations: true,
            hidden: vec![64, 64],
            activation: Activation::Tanh,
            init_log_std: -0.5,
            seed: 0,
        }
    }
}

impl PpoConfig {
    /// Table A.3 (drawer opening): 400 agents, 151 steps per batch, 5 epochs, 8 samples per
    /// agent and minibatch, step size 5e-4, desired KL 0.01, no entropy bonus.
    pub fn drawer() -> Self {
        Self {
            agents: 400,
            steps_per_agent: 151,
            epochs: 5,
            minibatch_per_agent: 8,
            learning_rate: 5e-4,
            target_kl: Some(0.01),
            adaptive_lr: true,
            ..Self::default()
        }
    }

    /// Table A.4 (swing-peg-in-hole): 100 agents, 64 steps per batch, 10 epochs.
    pub fn peg() -> Self {
        Self {
            agents: 100,
            steps_per_agent: 64,
            epochs: 10,
            ..Self::drawer()
        }
    }

    /// A preset by name: `default`, `drawer` (Table A.3) or `peg` (Table A.4).
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "default" => Some(Self::default()),
            "drawer" | "table-a3" => Some(Self::drawer()),
            "peg" | "table-a4" => Some(Self::peg()),
            _ => None,
        }
    }

    /// Checks the settings; the error names the first bad one.
    pub fn validate(&self) -> Result<(), crate::RlError> {
        let bad = |m: &str| Err(crate::RlError::Config(m.to_string()));
        if self.agents == 0 || self.steps_per_agent == 0 || self.minibatch_per_agent == 0 {
            return bad("agents, steps_per_agent and minibatch_per_agent must be ≥ 1");
        }
        if !(0.0..=1.0).contains(&self.gamma) || !(0.0..=1.0).contains(&self.gae_lambda) {
            return bad("gamma and gae_lambda must lie in [0, 1]");
        }
        if !(self.clip > 0.0 && self.learning_rate > 0.0) {
            return bad("clip and learning_rate must be > 0");
        }
        Ok(())
    }
}
