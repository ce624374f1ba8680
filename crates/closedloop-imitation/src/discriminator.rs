//! GAIL's discriminator (thesis Sec. 6.3, Eq. 6.2; Ho & Ermon 2016): D(s, a), the
//! probability that a state-action pair is the expert's, trained by Adam on binary
//! cross-entropy — expert pairs labelled 1, generator pairs 0 — over standardised
//! [s, a] rows (statistics of the expert data, fixed at construction) with the annealed
//! instance noise of Sec. 6.5. Each update reports the loss and both accuracies: an
//! accuracy near 1 on both sides is the instability the thesis warns of (a flat reward).
//! It does not compute the generator's reward ([`crate::reward`]) or step the policy.

use crate::ImitationError;
use crate::batch::{Pairs, split_tensors};
use crate::fitting::Fitting;
use crate::noise::InstanceNoise;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::activation::softplus;
use burn::tensor::{Device, Tensor};
use closedloop_core::seed::{Rng, rng_from_seed};
use closedloop_nets::convert::{tensor, values};
use closedloop_nets::{Activation, Backend, Discriminator, DiscriminatorConfig, device::seeded};
use closedloop_rl::ObsNormalizer;
use serde::{Deserialize, Serialize};

/// Settings of the discriminator's training.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DiscriminatorTraining {
    /// Network size and Adam schedule (`minibatch` pairs of each side per step).
    #[serde(flatten)]
    pub fit: Fitting,
    /// Instance noise on the standardised inputs.
    pub noise: InstanceNoise,
}

impl Default for DiscriminatorTraining {
    fn default() -> Self {
        Self {
            fit: Fitting {
                learning_rate: 3e-4,
                ..Fitting::default()
            },
            noise: InstanceNoise::default(),
        }
    }
}

/// One update's measurements.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DiscriminatorStats {
    /// Mean cross-entropy over the update's steps.
    pub loss: f64,
    /// Share of expert pairs with D > ½ after the update (without noise).
    pub expert_accuracy: f64,
    /// Share of generator pairs with D < ½ after the update (without noise).
    pub generator_accuracy: f64,
    /// The instance noise's standard deviation used.
    pub noise_std: f64,
}

/// The discriminator with its optimiser and input statistics.
pub struct GailDiscriminator {
    config: DiscriminatorTraining,
    net: Discriminator,
    optim: ModuleOptimizer,
    norm: ObsNormalizer,
    obs_dim: usize,
    action_dim: usize,
    device: Device,
    rng: Rng,
}

impl GailDiscriminator {
    /// The judge's exact state (see [`crate::resume`]).
    pub fn snapshot(&self) -> Result<crate::resume::JudgeSnapshot, ImitationError> {
        crate::resume::snapshot_judge(&self.net, &self.optim, &self.norm, &self.rng)
    }

    /// Continues from `snap`, a snapshot of a judge with the same settings.
    pub fn restore(&mut self, snap: &crate::resume::JudgeSnapshot) -> Result<(), ImitationError> {
        let (net, optim) =
            crate::resume::restore_judge(self.net.clone(), self.optim.clone(), snap)?;
        (self.net, self.optim) = (net, optim);
        self.norm = snap.state.norm.clone();
        self.rng = snap.state.rng.clone();
        Ok(())
    }

    /// A fresh discriminator for `expert`'s pairs (whose statistics standardise every
    /// input from now on).
    pub fn new(
        config: DiscriminatorTraining,
        expert: &Pairs,
        obs_dim: usize,
        action_dim: usize,
    ) -> Result<Self, ImitationError> {
        expert.check("the expert pairs", obs_dim, action_dim)?;
        let net = Self::fresh_net(&config.fit.hidden, obs_dim, action_dim, config.fit.seed)?;
        let mut norm = ObsNormalizer::new(obs_dim + action_dim);
        norm.update(&expert.joined());
        Self::from_parts(config, net, norm, obs_dim, action_dim)
    }

    /// A freshly initialised network of `hidden` widths for `obs_dim` + `action_dim`
    /// inputs, on the training device.
    pub(crate) fn fresh_net(
        hidden: &[usize],
        obs_dim: usize,
        action_dim: usize,
        seed: u64,
    ) -> Result<Discriminator, ImitationError> {
        let device = Backend::Flex.train_device()?;
        Ok(seeded(&device, seed, || {
            DiscriminatorConfig::new(obs_dim, action_dim)
                .with_hidden(hidden.to_vec())
                .with_activation(Activation::Tanh)
                .init(&device)
        }))
    }

    /// A discriminator from its network (on the training device) and input statistics (a
    /// fresh Adam).
    pub(crate) fn from_parts(
        config: DiscriminatorTraining,
        net: Discriminator,
        norm: ObsNormalizer,
        obs_dim: usize,
        action_dim: usize,
    ) -> Result<Self, ImitationError> {
        config.fit.validate("discriminator")?;
        if norm.mean.len() != obs_dim + action_dim {
            return Err(ImitationError::Mismatch(format!(
                "input statistics of {} dimensions for {obs_dim} + {action_dim}",
                norm.mean.len()
            )));
        }
        Ok(Self {
            rng: rng_from_seed(config.fit.seed ^ 0xD15C),
            optim: AdamConfig::new().init(),
            config,
            net,
            norm,
            obs_dim,
            action_dim,
            device: Backend::Flex.train_device()?,
        })
    }

    /// The discriminator's logits (log D − log(1 − D)) for `pairs`, without noise.
    pub fn logits(&self, pairs: &Pairs) -> Result<Vec<f64>, ImitationError> {
        self.scores().logits(pairs)
    }

    /// A copy of the current discriminator for scoring only: the network in validation
    /// mode on the plain device, with the input statistics.
    pub fn scores(&self) -> DiscriminatorScores {
        DiscriminatorScores {
            net: self.net.valid(),
            norm: self.norm.clone(),
            obs_dim: self.obs_dim,
            action_dim: self.action_dim,
            device: self.device.clone().inner(),
        }
    }

    /// `config.fit.steps` Adam steps on `expert` against `generator` at the noise level of
    /// `iteration`; returns the mean loss and the accuracies afterwards.
    pub fn update(
        &mut self,
        expert: &Pairs,
        generator: &Pairs,
        iteration: usize,
    ) -> Result<DiscriminatorStats, ImitationError> {
        expert.check("the expert pairs", self.obs_dim, self.action_dim)?;
        generator.check("the generator pairs", self.obs_dim, self.action_dim)?;
        let noise_std = self.config.noise.std(iteration);
        let (ex, ge) = (
            expert.standardised(&self.norm),
            generator.standardised(&self.norm),
        );
        let mut total = 0.0;
        for _ in 0..self.config.fit.steps {
            let mut rows = pick(&ex, &self.config.fit, &mut self.rng);
            let n_expert = rows.len();
            rows.extend(pick(&ge, &self.config.fit, &mut self.rng));
            InstanceNoise::perturb(noise_std, &mut rows, &mut self.rng);
            let labels: Vec<f32> = (0..rows.len())
                .map(|i| if i < n_expert { 1.0 } else { 0.0 })
                .collect();
            let n = rows.len();
            let (s, a) = split_tensors(&rows, self.obs_dim, &self.device)?;
            let y = tensor(labels, [n], &self.device)?;
            let loss = cross_entropy(self.net.forward(s, a), y);
            let l = f64::from(values(loss.clone().detach())?[0]);
            if !l.is_finite() {
                return Err(ImitationError::NonFinite {
                    what: "the discriminator's loss".into(),
                });
            }
            total += l;
            let grads = GradientsParams::from_grads(loss.backward(), &self.net);
            self.net = self
                .optim
                .step(self.config.fit.learning_rate, self.net.clone(), grads);
        }
        let share = |logits: Vec<f64>, expert_side: bool| {
            logits.iter().filter(|l| (**l > 0.0) == expert_side).count() as f64
                / logits.len() as f64
        };
        Ok(DiscriminatorStats {
            loss: total / self.config.fit.steps as f64,
            expert_accuracy: share(self.logits(expert)?, true),
            generator_accuracy: share(self.logits(generator)?, false),
            noise_std,
        })
    }

    /// The network (for checkpoints).
    pub fn net(&self) -> &Discriminator {
        &self.net
    }

    /// Its training settings.
    pub fn config(&self) -> &DiscriminatorTraining {
        &self.config
    }

    /// The state and action widths it judges.
    pub fn dims(&self) -> (usize, usize) {
        (self.obs_dim, self.action_dim)
    }

    /// The input statistics.
    pub fn normalizer(&self) -> &ObsNormalizer {
        &self.norm
    }
}

/// Mean binary cross-entropy of `logits` against 0/1 `labels`:
/// softplus(z) − y·z (= −y log σ(z) − (1 − y) log(1 − σ(z)), stable for any z).
///
/// # Shapes
/// - `logits`, `labels`: `[n]` → `[1]`
pub(crate) fn cross_entropy(logits: Tensor<1>, labels: Tensor<1>) -> Tensor<1> {
    (softplus(logits.clone(), 1.0) - logits * labels).mean()
}

/// A minibatch of `rows` (see [`Fitting::draw`]).
fn pick(rows: &[Vec<f64>], fit: &Fitting, rng: &mut Rng) -> Vec<Vec<f64>> {
    fit.draw(rows.len(), rng)
        .into_iter()
        .map(|i| rows[i].clone())
        .collect()
}

/// A snapshot of the discriminator that scores pairs ([`GailDiscriminator::scores`]).
#[derive(Debug, Clone)]
pub struct DiscriminatorScores {
    net: Discriminator,
    norm: ObsNormalizer,
    obs_dim: usize,
    action_dim: usize,
    device: Device,
}

impl DiscriminatorScores {
    /// The logits (log D − log(1 − D)) for `pairs`.
    pub fn logits(&self, pairs: &Pairs) -> Result<Vec<f64>, ImitationError> {
        pairs.check("the scored pairs", self.obs_dim, self.action_dim)?;
        let (s, a) = split_tensors(&pairs.standardised(&self.norm), self.obs_dim, &self.device)?;
        let out = values(self.net.forward(s, a))?;
        Ok(out.into_iter().map(f64::from).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::seed::standard_normal;

    fn cloud(n: usize, centre: f64, seed: u64) -> Pairs {
        let mut rng = rng_from_seed(seed);
        let mut g = || centre + 0.3 * standard_normal(&mut rng);
        Pairs {
            obs: (0..n).map(|_| vec![g(), g()]).collect(),
            actions: (0..n).map(|_| vec![g()]).collect(),
        }
    }

    #[test]
    fn it_separates_two_clouds_and_noise_keeps_it_unsure() {
        let (expert, generator) = (cloud(400, 1.0, 1), cloud(400, -1.0, 2));
        let cfg = DiscriminatorTraining {
            fit: Fitting {
                steps: 60,
                minibatch: 128,
                learning_rate: 3e-3,
                ..Fitting::default()
            },
            noise: InstanceNoise::NONE,
        };
        let mut d = GailDiscriminator::new(cfg.clone(), &expert, 2, 1).expect("new");
        let s = d.update(&expert, &generator, 0).expect("update");
        assert!(
            s.expert_accuracy > 0.95 && s.generator_accuracy > 0.95,
            "{s:?}"
        );
        // Heavy instance noise: the two clouds overlap, the logits stay near 0.
        let noisy = DiscriminatorTraining {
            noise: InstanceNoise {
                initial_std: 20.0,
                final_std: 20.0,
                anneal_iterations: 0,
            },
            ..cfg
        };
        let mut d2 = GailDiscriminator::new(noisy, &expert, 2, 1).expect("new");
        let s2 = d2.update(&expert, &generator, 0).expect("update");
        let spread = |d: &GailDiscriminator| {
            d.logits(&expert)
                .expect("l")
                .iter()
                .map(|l| l.abs())
                .sum::<f64>()
                / 400.0
        };
        assert!(
            spread(&d2) < 0.5 * spread(&d),
            "{} vs {}",
            spread(&d2),
            spread(&d)
        );
        assert_eq!(s2.noise_std, 20.0);
    }

    #[test]
    fn mismatched_pairs_are_refused() {
        let expert = cloud(10, 0.0, 1);
        assert!(GailDiscriminator::new(DiscriminatorTraining::default(), &expert, 3, 1).is_err());
        let mut d =
            GailDiscriminator::new(DiscriminatorTraining::default(), &expert, 2, 1).expect("new");
        let short = Pairs {
            obs: vec![vec![0.0, 0.0]],
            actions: vec![],
        };
        let e = d.update(&expert, &short, 0).expect_err("short").to_string();
        assert!(e.contains("generator pairs"), "{e}");
    }
}
