//! The networks of the intention GAN (thesis Sec. 6.4–6.5, Eq. 6.8–6.9): the discriminator
//! D(s, a), the intention predictor p(i | s, a) and the multi-modal policy π(a | s, i).
//! Training (GAIL / TRPO, instance noise) lives in the imitation crate.

use crate::mlp::{
    Activation, GaussianPolicy, GaussianPolicyConfig, Mlp, MlpConfig, gaussian_log_prob,
};
use burn::config::Config;
use burn::module::{Module, Param};
use burn::tensor::activation::log_softmax;
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};

/// The latent intention's distribution p(i).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Latent {
    /// Categorical with `k` values, fed to the policy one-hot.
    Categorical(usize),
    /// Uniform on [-1, 1]^d.
    Continuous(usize),
}

impl Latent {
    /// Width of the intention vector fed to the networks.
    pub fn dim(self) -> usize {
        match self {
            Self::Categorical(k) | Self::Continuous(k) => k,
        }
    }
}

/// Config of [`Discriminator`].
#[derive(Config, Debug)]
pub struct DiscriminatorConfig {
    /// State width.
    pub obs_dim: usize,
    /// Action width.
    pub action_dim: usize,
    /// Hidden widths.
    #[config(default = "vec![64, 64]")]
    pub hidden: Vec<usize>,
    /// Hidden nonlinearity.
    #[config(default = "Activation::Tanh")]
    pub activation: Activation,
}

/// D(s, a) as a logit (sigmoid = probability that the pair is the expert's).
/// Tensor names `net.layers.{k}.weight|bias`.
#[derive(Module, Debug)]
pub struct Discriminator {
    /// The MLP on [s, a].
    pub net: Mlp,
}

impl DiscriminatorConfig {
    /// Builds the discriminator on `device`.
    pub fn init(&self, device: &Device) -> Discriminator {
        Discriminator {
            net: MlpConfig::new(self.obs_dim + self.action_dim, self.hidden.clone(), 1)
                .with_activation(self.activation)
                .init(device),
        }
    }
}

impl Discriminator {
    /// # Shapes
    /// - `obs`: `[batch, obs_dim]`, `actions`: `[batch, action_dim]`
    /// - output: `[batch]` logits
    pub fn forward(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<1> {
        let b = obs.dims()[0];
        self.net
            .forward(Tensor::cat(vec![obs, actions], 1))
            .reshape([b])
    }
}

/// Config of [`IntentionPredictor`].
#[derive(Config, Debug)]
pub struct IntentionPredictorConfig {
    /// State width.
    pub obs_dim: usize,
    /// Action width.
    pub action_dim: usize,
    /// The latent's distribution.
    pub latent: Latent,
    /// Hidden widths.
    #[config(default = "vec![64, 64]")]
    pub hidden: Vec<usize>,
}

/// p(i | s, a): a softmax over the k intentions, or a diagonal Gaussian over the continuous
/// intention. Tensor names `net.layers.{k}.weight|bias` and, continuous only, `log_std`.
#[derive(Module, Debug)]
pub struct IntentionPredictor {
    /// The MLP on [s, a] (logits or Gaussian mean).
    pub net: Mlp,
    /// Log standard deviation of the continuous head.
    pub log_std: Option<Param<Tensor<1>>>,
}

impl IntentionPredictorConfig {
    /// Builds the predictor on `device`.
    pub fn init(&self, device: &Device) -> IntentionPredictor {
        let d = self.latent.dim();
        IntentionPredictor {
            net: MlpConfig::new(self.obs_dim + self.action_dim, self.hidden.clone(), d)
                .init(device),
            log_std: matches!(self.latent, Latent::Continuous(_))
                .then(|| Param::from_tensor(Tensor::<1>::zeros([d], device))),
        }
    }
}

impl IntentionPredictor {
    /// Logits (categorical) or mean (continuous).
    ///
    /// # Shapes
    /// - `obs`: `[batch, obs_dim]`, `actions`: `[batch, action_dim]`
    /// - output: `[batch, latent_dim]`
    pub fn forward(&self, obs: Tensor<2>, actions: Tensor<2>) -> Tensor<2> {
        self.net.forward(Tensor::cat(vec![obs, actions], 1))
    }

    /// log p(i | s, a) of the given intentions (one-hot rows for a categorical latent).
    ///
    /// # Shapes
    /// - `obs`: `[batch, obs_dim]`, `actions`: `[batch, action_dim]`,
    ///   `intentions`: `[batch, latent_dim]`
    /// - output: `[batch]`
    pub fn log_prob(&self, obs: Tensor<2>, actions: Tensor<2>, intentions: Tensor<2>) -> Tensor<1> {
        let b = obs.dims()[0];
        let out = self.forward(obs, actions);
        match &self.log_std {
            None => log_softmax(out, 1).mul(intentions).sum_dim(1).reshape([b]),
            Some(ls) => gaussian_log_prob(out, ls.val(), intentions),
        }
    }
}

/// Config of [`MultimodalPolicy`].
#[derive(Config, Debug)]
pub struct MultimodalPolicyConfig {
    /// State width.
    pub obs_dim: usize,
    /// Action width.
    pub action_dim: usize,
    /// The latent's distribution.
    pub latent: Latent,
    /// Hidden widths.
    #[config(default = "vec![64, 64]")]
    pub hidden: Vec<usize>,
}

/// π(a | s, i): a Gaussian policy on the state concatenated with the intention.
/// Tensor names `policy.mean.layers.{k}.weight|bias`, `policy.log_std`.
#[derive(Module, Debug)]
pub struct MultimodalPolicy {
    /// The Gaussian policy on [s, i].
    pub policy: GaussianPolicy,
}

impl MultimodalPolicyConfig {
    /// Builds the policy on `device`.
    pub fn init(&self, device: &Device) -> MultimodalPolicy {
        MultimodalPolicy {
            policy: GaussianPolicyConfig::new(self.obs_dim + self.latent.dim(), self.action_dim)
                .with_hidden(self.hidden.clone())
                .init(device),
        }
    }
}

impl MultimodalPolicy {
    /// Mean action for each state and intention.
    ///
    /// # Shapes
    /// - `obs`: `[batch, obs_dim]`, `intentions`: `[batch, latent_dim]`
    /// - output: `[batch, action_dim]`
    pub fn forward(&self, obs: Tensor<2>, intentions: Tensor<2>) -> Tensor<2> {
        self.policy.forward(Tensor::cat(vec![obs, intentions], 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::values;

    #[test]
    fn categorical_log_probs_normalise_over_intentions() {
        let device = Device::flex();
        let p = IntentionPredictorConfig::new(3, 2, Latent::Categorical(4)).init(&device);
        let obs = Tensor::<2>::random([1, 3], burn::tensor::Distribution::Default, &device);
        let act = Tensor::<2>::random([1, 2], burn::tensor::Distribution::Default, &device);
        let total: f64 = (0..4)
            .map(|k| {
                let mut one_hot = vec![0.0f32; 4];
                one_hot[k] = 1.0;
                let i = crate::convert::tensor(one_hot, [1, 4], &device).expect("t");
                let lp = values(p.log_prob(obs.clone(), act.clone(), i)).expect("v")[0];
                f64::from(lp).exp()
            })
            .sum();
        assert!((total - 1.0).abs() < 1e-5, "{total}");
    }

    #[test]
    fn shapes_of_the_three_nets() {
        let device = Device::flex();
        let d = DiscriminatorConfig::new(3, 2).init(&device);
        let pol = MultimodalPolicyConfig::new(3, 2, Latent::Continuous(1)).init(&device);
        let pred = IntentionPredictorConfig::new(3, 2, Latent::Continuous(1)).init(&device);
        let s = Tensor::<2>::zeros([5, 3], &device);
        let a = Tensor::<2>::zeros([5, 2], &device);
        let i = Tensor::<2>::zeros([5, 1], &device);
        assert_eq!(d.forward(s.clone(), a.clone()).dims(), [5]);
        assert_eq!(pol.forward(s.clone(), i.clone()).dims(), [5, 2]);
        assert_eq!(pred.log_prob(s, a, i).dims(), [5]);
    }
}
