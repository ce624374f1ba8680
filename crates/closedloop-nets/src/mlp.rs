//! Multi-layer perceptrons and the Gaussian policy / value nets used by PPO, TRPO and the
//! intention-GAN generator (Sec. 6.4), and as MDGPS global policies.
//!
//! The Gaussian policy is π(a|s) = N(μ_θ(s), diag(exp(2 log σ))) with a state-independent,
//! learned `log_std` — the usual parametrisation of PPO/TRPO on MuJoCo.

use burn::config::Config;
use burn::module::{Module, Param};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::{relu, tanh};
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};

/// Hidden-layer nonlinearity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    /// tanh (the PPO/TRPO default).
    #[default]
    Tanh,
    /// max(0, x).
    Relu,
}

/// Config of [`Mlp`].
#[derive(Config, Debug)]
pub struct MlpConfig {
    /// Input width.
    pub input: usize,
    /// Hidden widths.
    pub hidden: Vec<usize>,
    /// Output width (linear output layer).
    pub output: usize,
    /// Hidden nonlinearity.
    #[config(default = "Activation::Tanh")]
    pub activation: Activation,
}

/// Linear layers with a nonlinearity between them. Tensor names `layers.{k}.weight|bias`.
#[derive(Module, Debug)]
pub struct Mlp {
    /// The layers, input first.
    pub layers: Vec<Linear>,
    #[module(skip)]
    activation: Activation,
}

impl MlpConfig {
    /// Builds the MLP on `device`.
    pub fn init(&self, device: &Device) -> Mlp {
        let mut widths = vec![self.input];
        widths.extend(&self.hidden);
        widths.push(self.output);
        Mlp {
            layers: widths
                .windows(2)
                .map(|w| LinearConfig::new(w[0], w[1]).init(device))
                .collect(),
            activation: self.activation,
        }
    }
}

impl Mlp {
    /// # Shapes
    /// - `x`: `[batch, input]`
    /// - output: `[batch, output]`
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let last = self.layers.len() - 1;
        let mut x = x;
        for (k, layer) in self.layers.iter().enumerate() {
            x = layer.forward(x);
            if k < last {
                x = match self.activation {
                    Activation::Tanh => tanh(x),
                    Activation::Relu => relu(x),
                };
            }
        }
        x
    }

    /// Scales the output layer's weights and zeroes its bias (small initial outputs, as
    /// PPO implementations initialise their policy heads).
    pub fn scale_output(mut self, factor: f64) -> Self {
        if let Some(last) = self.layers.pop() {
            // New leaves: a parameter computed from the old one would keep it in its graph.
            let leaf = |t: Tensor<2>| {
                let t = t.detach();
                if t.device().is_autodiff() {
                    t.require_grad()
                } else {
                    t
                }
            };
            let weight = last.weight.map(|w| leaf(w.mul_scalar(factor)));
            let bias = last.bias.map(|b| {
                b.map(|b| {
                    let z = b.zeros_like();
                    if z.device().is_autodiff() {
                        z.require_grad()
                    } else {
                        z
                    }
                })
            });
            self.layers.push(Linear { weight, bias });
        }
        self
    }
}

/// Config of [`GaussianPolicy`].
#[derive(Config, Debug)]
pub struct GaussianPolicyConfig {
    /// Observation width.
    pub obs_dim: usize,
    /// Action width.
    pub action_dim: usize,
    /// Hidden widths of the mean network.
    #[config(default = "vec![64, 64]")]
    pub hidden: Vec<usize>,
    /// Hidden nonlinearity.
    #[config(default = "Activation::Tanh")]
    pub activation: Activation,
    /// Initial log standard deviation of every action dimension.
    #[config(default = -0.5)]
    pub init_log_std: f64,
}

/// Diagonal Gaussian policy with a state-independent log standard deviation.
/// Tensor names `mean.layers.{k}.weight|bias`, `log_std`.
#[derive(Module, Debug)]
pub struct GaussianPolicy {
    /// Mean network.
    pub mean: Mlp,
    /// Log standard deviations `[action_dim]`.
    pub log_std: Param<Tensor<1>>,
}

const LOG_2PI: f64 = 1.837_877_066_409_345_5;

impl GaussianPolicyConfig {
    /// Builds the policy on `device` (output layer scaled by 0.01).
    pub fn init(&self, device: &Device) -> GaussianPolicy {
        let mean = MlpConfig::new(self.obs_dim, self.hidden.clone(), self.action_dim)
            .with_activation(self.activation)
            .init(device)
            .scale_output(0.01);
        let log_std = Tensor::<1>::ones([self.action_dim], device).mul_scalar(self.init_log_std);
        GaussianPolicy {
            mean,
            log_std: Param::from_tensor(log_std),
        }
    }
}

impl GaussianPolicy {
    /// Mean action.
    ///
    /// # Shapes
    /// - `obs`: `[batch, obs_dim]`
    /// - output: `[batch, action_dim]`
    pub fn forward(&self, obs: Tensor<2>) -> Tensor<2> {
        self.mean.forward(obs)
    }

    /// Log-density of `actions` under the policy at `obs`.
    ///
    /// # Shapes
    /// - `obs`: `[batch, obs_dim]`, `actions`: `[batch, action_dim]`
    /// - output: `[batch]`
    pub fn log_prob(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<1> {
        let mu = self.forward(obs);
        gaussian_log_prob(mu, self.log_std.val(), actions)
    }

    /// Entropy of the action distribution (the same at every state).
    ///
    /// # Shapes
    /// - output: `[1]`
    pub fn entropy(&self) -> Tensor<1> {
        let a = self.log_std.dims()[0] as f64;
        self.log_std
            .val()
            .sum()
            .add_scalar(0.5 * a * (1.0 + LOG_2PI))
    }
}

/// log N(x; μ, diag(exp(log_std))²) summed over the last dimension.
///
/// # Shapes
/// - `mu`, `x`: `[batch, d]`; `log_std`: `[d]`
/// - output: `[batch]`
pub fn gaussian_log_prob(mu: Tensor<2>, log_std: Tensor<1>, x: Tensor<2>) -> Tensor<1> {
    let [b, d] = mu.dims();
    let ls = log_std.reshape([1, d]);
    let z = (x - mu).div(ls.clone().exp());
    let per_dim = z.square().mul_scalar(-0.5) - ls - LOG_2PI * 0.5;
    per_dim.sum_dim(1).reshape([b])
}

/// Config of a state-value net V(s) (an [`Mlp`] with one output).
#[derive(Config, Debug)]
pub struct ValueNetConfig {
    /// Observation width.
    pub obs_dim: usize,
    /// Hidden widths.
    #[config(default = "vec![64, 64]")]
    pub hidden: Vec<usize>,
    /// Hidden nonlinearity.
    #[config(default = "Activation::Tanh")]
    pub activation: Activation,
}

/// State-value net. Tensor names `net.layers.{k}.weight|bias`.
#[derive(Module, Debug)]
pub struct ValueNet {
    /// The MLP.
    pub net: Mlp,
}

impl ValueNetConfig {
    /// Builds the value net on `device`.
    pub fn init(&self, device: &Device) -> ValueNet {
        ValueNet {
            net: MlpConfig::new(self.obs_dim, self.hidden.clone(), 1)
                .with_activation(self.activation)
                .init(device),
        }
    }
}

impl ValueNet {
    /// # Shapes
    /// - `obs`: `[batch, obs_dim]`
    /// - output: `[batch]`
    pub fn forward(&self, obs: Tensor<2>) -> Tensor<1> {
        let b = obs.dims()[0];
        self.net.forward(obs).reshape([b])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::{tensor, values};

    #[test]
    fn log_prob_matches_the_closed_form() {
        let device = Device::flex();
        let mu = tensor(vec![0.0, 1.0], [1, 2], &device).expect("t");
        let ls = tensor(vec![0.0, (2.0f32).ln()], [2], &device).expect("t");
        let x = tensor(vec![1.0, 1.0], [1, 2], &device).expect("t");
        let lp = values(gaussian_log_prob(mu, ls, x)).expect("v")[0] as f64;
        let expect = (-0.5 - 0.5 * LOG_2PI) + (-(2.0f64).ln() - 0.5 * LOG_2PI);
        assert!((lp - expect).abs() < 1e-5, "{lp} vs {expect}");
    }

    #[test]
    fn policy_and_value_shapes() {
        let device = Device::flex();
        let pi = GaussianPolicyConfig::new(5, 2).init(&device);
        let v = ValueNetConfig::new(5).init(&device);
        let obs = Tensor::<2>::zeros([7, 5], &device);
        assert_eq!(pi.forward(obs.clone()).dims(), [7, 2]);
        assert_eq!(v.forward(obs.clone()).dims(), [7]);
        let e = values(pi.entropy()).expect("v")[0] as f64;
        assert!((e - 2.0 * (-0.5 + 0.5 * (1.0 + LOG_2PI))).abs() < 1e-5);
    }
}
