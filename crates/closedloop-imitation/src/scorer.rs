//! The generator's reward as the envs read it: a snapshot of the discriminator and the
//! intention predictor after an update (plain-device copies, so that scoring never
//! touches the training graph), scoring one (s, a, i) per call with
//! [`crate::reward::GeneratorReward`]. It does not update anything.

use crate::batch::Pairs;
use crate::discriminator::{DiscriminatorScores, GailDiscriminator};
use crate::intention::{IntentionTrainer, PredictorScores};
use crate::latent_env::PairReward;
use crate::reward::GeneratorReward;

/// The reward of the last update.
pub struct GeneratorScorer {
    discriminator: DiscriminatorScores,
    predictor: Option<PredictorScores>,
    reward: GeneratorReward,
}

impl GeneratorScorer {
    /// Scores with copies of `discriminator` and (intention GAN) `predictor`.
    pub fn snapshot(
        discriminator: &GailDiscriminator,
        predictor: Option<&IntentionTrainer>,
        reward: GeneratorReward,
    ) -> Self {
        Self {
            discriminator: discriminator.scores(),
            predictor: predictor.map(IntentionTrainer::scores),
            reward,
        }
    }
}

impl PairReward for GeneratorScorer {
    /// r(s, a, i); NaN-free: a pair the networks cannot score gets the worst reward the
    /// discriminator term allows at logit −50.
    fn reward(&self, obs: &[f64], action: &[f64], intention: &[f64]) -> f64 {
        let pair = Pairs {
            obs: vec![obs.to_vec()],
            actions: vec![action.to_vec()],
        };
        let logit = self
            .discriminator
            .logits(&pair)
            .ok()
            .and_then(|l| l.first().copied())
            .unwrap_or(-50.0);
        let log_p = self.predictor.as_ref().and_then(|p| {
            p.log_probs(&pair, &[intention.to_vec()])
                .ok()
                .and_then(|l| l.first().copied())
        });
        self.reward
            .rewards(&[logit], log_p.as_ref().map(std::slice::from_ref))
            .ok()
            .and_then(|r| r.first().copied())
            .unwrap_or(self.reward.discriminator_term(-50.0))
    }
}
