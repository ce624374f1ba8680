//! The intention predictor p(i | s, a) of the intention GAN (thesis Sec. 6.4, Eq. 6.8):
//! trained by Adam to maximise the log-likelihood of the intention each generator pair
//! was sampled with, on the same standardised [s, a] rows as the discriminator. Its loss
//! is Sec. 6.5's collapse diagnostic — high or rising when the policy does the same
//! thing for every intention. Its log-probabilities enter the generator's reward
//! ([`crate::reward`]). A documented variant conditions on the state only
//! ([`PredictorInputs::State`]). It does not sample intentions ([`crate::latent`]).

use crate::ImitationError;
use crate::batch::{Pairs, split_tensors};
use crate::fitting::Fitting;
use crate::latent::LatentSpec;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::Device;
use closedloop_core::seed::{Rng, rng_from_seed};
use closedloop_nets::convert::{matrix, values};
use closedloop_nets::{Backend, IntentionPredictor, IntentionPredictorConfig, device::seeded};
use closedloop_rl::ObsNormalizer;
use serde::{Deserialize, Serialize};

/// What the predictor conditions on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PredictorInputs {
    /// p(i | s, a), the thesis' Eq. 6.8.
    #[default]
    StateAction,
    /// p(i | s): the standardised actions are zeroed before the network, so intentions
    /// can be told apart only by the states they visit, not by offsets in their actions.
    State,
}

/// Settings of the predictor's training.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct PredictorTraining {
    /// Network size and Adam schedule.
    #[serde(flatten)]
    pub fit: Fitting,
    /// What it conditions on.
    pub inputs: PredictorInputs,
}

/// `pairs` as standardised [s, a] rows, the action columns zeroed for a state-only
/// predictor.
fn rows(
    pairs: &Pairs,
    norm: &ObsNormalizer,
    inputs: PredictorInputs,
    obs_dim: usize,
) -> Vec<Vec<f64>> {
    let mut rows = pairs.standardised(norm);
    if inputs == PredictorInputs::State {
        for r in &mut rows {
            r[obs_dim..].iter_mut().for_each(|v| *v = 0.0);
        }
    }
    rows
}

/// The predictor with its optimiser.
pub struct IntentionTrainer {
    config: PredictorTraining,
    latent: LatentSpec,
    net: IntentionPredictor,
    optim: ModuleOptimizer,
    norm: ObsNormalizer,
    obs_dim: usize,
    action_dim: usize,
    device: Device,
    rng: Rng,
}

impl IntentionTrainer {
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

    /// A fresh predictor of `latent` over pairs standardised by `norm` (the
    /// discriminator's statistics).
    pub fn new(
        config: PredictorTraining,
        latent: LatentSpec,
        norm: ObsNormalizer,
        obs_dim: usize,
        action_dim: usize,
    ) -> Result<Self, ImitationError> {
        if norm.mean.len() != obs_dim + action_dim {
            return Err(ImitationError::Mismatch(format!(
                "input statistics of {} dimensions for {obs_dim} + {action_dim}",
                norm.mean.len()
            )));
        }
        config.fit.validate("predictor")?;
        let device = Backend::Flex.train_device()?;
        let net = seeded(&device, config.fit.seed, || {
            IntentionPredictorConfig::new(obs_dim, action_dim, latent.0)
                .with_hidden(config.fit.hidden.clone())
                .init(&device)
        });
        Ok(Self {
            rng: rng_from_seed(config.fit.seed ^ 0x1A7E),
            optim: AdamConfig::new().init(),
            config,
            latent,
            net,
            norm,
            obs_dim,
            action_dim,
            device,
        })
    }

    /// log p(i | s, a) for each pair and its intention.
    pub fn log_probs(
        &self,
        pairs: &Pairs,
        intentions: &[Vec<f64>],
    ) -> Result<Vec<f64>, ImitationError> {
        self.scores().log_probs(pairs, intentions)
    }

    /// A copy of the current predictor for scoring only: the network in validation mode
    /// on the plain device, with the input statistics.
    pub fn scores(&self) -> PredictorScores {
        PredictorScores {
            net: self.net.valid(),
            latent: self.latent,
            inputs: self.config.inputs,
            norm: self.norm.clone(),
            obs_dim: self.obs_dim,
            action_dim: self.action_dim,
            device: self.device.clone().inner(),
        }
    }

    /// `config.steps` Adam steps on the negative log-likelihood; returns its mean over
    /// all the pairs afterwards.
    pub fn update(
        &mut self,
        pairs: &Pairs,
        intentions: &[Vec<f64>],
    ) -> Result<f64, ImitationError> {
        check(
            pairs,
            intentions,
            self.obs_dim,
            self.action_dim,
            self.latent,
        )?;
        let rows = rows(pairs, &self.norm, self.config.inputs, self.obs_dim);
        for _ in 0..self.config.fit.steps {
            let pick = self.config.fit.draw(rows.len(), &mut self.rng);
            let r: Vec<Vec<f64>> = pick.iter().map(|&k| rows[k].clone()).collect();
            let it: Vec<Vec<f64>> = pick.iter().map(|&k| intentions[k].clone()).collect();
            let (s, a) = split_tensors(&r, self.obs_dim, &self.device)?;
            let i = matrix(&it, self.latent.dim(), &self.device)?;
            let loss = self.net.log_prob(s, a, i).mean().neg();
            if !values(loss.clone().detach())?[0].is_finite() {
                return Err(ImitationError::NonFinite {
                    what: "the intention predictor's loss".into(),
                });
            }
            let grads = GradientsParams::from_grads(loss.backward(), &self.net);
            self.net = self
                .optim
                .step(self.config.fit.learning_rate, self.net.clone(), grads);
        }
        let lp = self.log_probs(pairs, intentions)?;
        Ok(-lp.iter().sum::<f64>() / lp.len() as f64)
    }

    /// The network (for checkpoints).
    pub fn net(&self) -> &IntentionPredictor {
        &self.net
    }
}

/// Checks that `intentions` match `pairs` one to one and have `latent`'s width.
fn check(
    pairs: &Pairs,
    intentions: &[Vec<f64>],
    obs_dim: usize,
    action_dim: usize,
    latent: LatentSpec,
) -> Result<(), ImitationError> {
    pairs.check("the generator pairs", obs_dim, action_dim)?;
    if intentions.len() != pairs.len() || intentions.iter().any(|i| i.len() != latent.dim()) {
        return Err(ImitationError::Mismatch(format!(
            "{} intentions of width {} for {} pairs",
            intentions.len(),
            latent.dim(),
            pairs.len()
        )));
    }
    Ok(())
}

/// A snapshot of the predictor that scores pairs ([`IntentionTrainer::scores`]).
#[derive(Debug, Clone)]
pub struct PredictorScores {
    net: IntentionPredictor,
    latent: LatentSpec,
    inputs: PredictorInputs,
    norm: ObsNormalizer,
    obs_dim: usize,
    action_dim: usize,
    device: Device,
}

impl PredictorScores {
    /// log p(i | s, a) for each pair and its intention.
    pub fn log_probs(
        &self,
        pairs: &Pairs,
        intentions: &[Vec<f64>],
    ) -> Result<Vec<f64>, ImitationError> {
        check(
            pairs,
            intentions,
            self.obs_dim,
            self.action_dim,
            self.latent,
        )?;
        let rows = rows(pairs, &self.norm, self.inputs, self.obs_dim);
        let (s, a) = split_tensors(&rows, self.obs_dim, &self.device)?;
        let i = matrix(intentions, self.latent.dim(), &self.device)?;
        let lp = values(self.net.log_prob(s, a, i))?;
        Ok(lp.into_iter().map(f64::from).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::latent::one_hot;
    use closedloop_core::seed::standard_normal;
    use closedloop_nets::Latent;

    /// Two intentions whose actions differ (a multi-modal generator) or do not (collapsed).
    fn pairs(separated: bool) -> (Pairs, Vec<Vec<f64>>) {
        let mut rng = rng_from_seed(3);
        let (mut p, mut ints) = (Pairs::default(), Vec::new());
        for n in 0..400 {
            let k = n % 2;
            let shift = if separated { 2.0 * k as f64 - 1.0 } else { 0.0 };
            p.obs.push(vec![standard_normal(&mut rng)]);
            p.actions
                .push(vec![shift + 0.3 * standard_normal(&mut rng)]);
            ints.push(one_hot(2, k));
        }
        (p, ints)
    }

    #[test]
    fn the_loss_tells_a_multimodal_policy_from_a_collapsed_one() {
        let mut loss = Vec::new();
        for (separated, inputs) in [
            (true, PredictorInputs::StateAction),
            (false, PredictorInputs::StateAction),
            (true, PredictorInputs::State),
        ] {
            let (p, ints) = pairs(separated);
            let mut norm = ObsNormalizer::new(2);
            norm.update(&p.joined());
            let cfg = PredictorTraining {
                fit: Fitting {
                    steps: 150,
                    minibatch: 128,
                    learning_rate: 3e-3,
                    ..Fitting::default()
                },
                inputs,
            };
            let mut t = IntentionTrainer::new(cfg, LatentSpec(Latent::Categorical(2)), norm, 1, 1)
                .expect("new");
            loss.push(t.update(&p, &ints).expect("update"));
        }
        // Separable: near 0 nats; collapsed: near ln 2 ≈ 0.69 (nothing to infer); told
        // apart only by their actions, which a state-only predictor does not see: ln 2.
        assert!(loss[0] < 0.15, "{loss:?}");
        assert!(loss[1] > 0.6, "{loss:?}");
        assert!(loss[2] > 0.6, "{loss:?}");
    }

    #[test]
    fn intentions_of_the_wrong_width_are_refused() {
        let (p, _) = pairs(true);
        let t = IntentionTrainer::new(
            PredictorTraining::default(),
            LatentSpec(Latent::Categorical(3)),
            ObsNormalizer::new(2),
            1,
            1,
        )
        .expect("new");
        let e = t
            .log_probs(&p, &vec![vec![1.0, 0.0]; 400])
            .expect_err("width");
        assert!(e.to_string().contains("width 3"), "{e}");
    }
}
