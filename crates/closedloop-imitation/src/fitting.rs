//! The settings both learned judges of the intention GAN — the discriminator and the
//! intention predictor — are fitted with: an MLP's hidden widths and a few Adam steps on
//! minibatches drawn without replacement, with their checks. It does not fit anything.

use crate::ImitationError;
use closedloop_core::seed::Rng;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// Network size and Adam schedule of one update.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Fitting {
    /// Hidden widths.
    pub hidden: Vec<usize>,
    /// Adam step size.
    pub learning_rate: f64,
    /// Adam steps per update.
    pub steps: usize,
    /// Pairs per step (of each side, for the discriminator).
    pub minibatch: usize,
    /// Seed of the weights and of the minibatch draws.
    pub seed: u64,
}

impl Default for Fitting {
    fn default() -> Self {
        Self {
            hidden: vec![64, 64],
            learning_rate: 1e-3,
            steps: 10,
            minibatch: 256,
            seed: 0,
        }
    }
}

impl Fitting {
    /// Refuses an empty schedule or a step size that is not positive.
    pub(crate) fn validate(&self, what: &str) -> Result<(), ImitationError> {
        if self.steps == 0
            || self.minibatch == 0
            || self.learning_rate.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            return Err(ImitationError::Config(format!(
                "{what} training needs steps, minibatch and learning_rate > 0"
            )));
        }
        Ok(())
    }

    /// Up to `minibatch` of the indices `0..n`, drawn without replacement (all of them
    /// when fewer).
    pub(crate) fn draw(&self, n: usize, rng: &mut Rng) -> Vec<usize> {
        let mut idx: Vec<usize> = (0..n).collect();
        idx.shuffle(rng);
        idx.truncate(self.minibatch);
        idx
    }
}
