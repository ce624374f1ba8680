//! The actor-critic pair trained by PPO and TRPO: a diagonal-Gaussian policy and a value net
//! on the (normalised) observation, as one Burn module so that one optimiser steps both.

use burn::module::Module;
use burn::tensor::Device;
use closedloop_nets::{Activation, GaussianPolicy, GaussianPolicyConfig, ValueNet, ValueNetConfig};

/// Policy and value net. Tensor names `policy.mean.layers.{k}.*`, `policy.log_std`,
/// `value.net.layers.{k}.*`.
#[derive(Module, Debug)]
pub struct ActorCritic {
    /// π(a|s).
    pub policy: GaussianPolicy,
    /// V(s).
    pub value: ValueNet,
}

impl ActorCritic {
    /// Builds both nets on `device`.
    pub fn new(
        obs_dim: usize,
        action_dim: usize,
        hidden: &[usize],
        activation: Activation,
        init_log_std: f64,
        device: &Device,
    ) -> Self {
        Self {
            policy: GaussianPolicyConfig::new(obs_dim, action_dim)
                .with_hidden(hidden.to_vec())
                .with_activation(activation)
                .with_init_log_std(init_log_std)
                .init(device),
            value: ValueNetConfig::new(obs_dim)
                .with_hidden(hidden.to_vec())
                .with_activation(activation)
                .init(device),
        }
    }
}
