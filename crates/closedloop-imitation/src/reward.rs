//! The generator's reward of the intention GAN (thesis Eq. 6.9): per state-action pair,
//! a discriminator term plus λ_I · log p(i | s, a), the latent intention cost (λ_I = 0
//! gives plain GAIL, Eq. 6.3). The entropy term λ_H′ H(π) belongs to the policy optimiser
//! (its entropy coefficient), not here.
//!
//! The discriminator term comes in two sign conventions, with D = P(expert | s, a):
//! - [`DiscriminatorTerm::LogD`]: log D ≤ 0, a penalty every step, so on tasks that end
//!   early (a walker that falls) the generator gains by ending episodes;
//! - [`DiscriminatorTerm::NegLogOneMinusD`] (default): −log(1 − D) ≥ 0, a bonus every step,
//!   which favours surviving — GAIL's cost log D_gen with D_gen = 1 − D.
//!
//! On fixed-horizon tasks (the reachers) the two differ only in their shape. Both are
//! computed from the logit z = log D − log(1 − D) without overflow.

use crate::ImitationError;
use serde::{Deserialize, Serialize};

/// The discriminator's contribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DiscriminatorTerm {
    /// log D(s, a).
    LogD,
    /// −log(1 − D(s, a)).
    #[default]
    NegLogOneMinusD,
}

/// Weights of the reward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GeneratorReward {
    /// The discriminator term's convention.
    pub term: DiscriminatorTerm,
    /// λ_I, the weight of log p(i | s, a).
    pub lambda_intention: f64,
}

impl Default for GeneratorReward {
    fn default() -> Self {
        Self {
            term: DiscriminatorTerm::default(),
            lambda_intention: 1.0,
        }
    }
}

/// log(1 + eˣ) without overflow.
fn softplus(x: f64) -> f64 {
    x.max(0.0) + (-x.abs()).exp().ln_1p()
}

impl GeneratorReward {
    /// The discriminator term for logit `z`.
    pub fn discriminator_term(&self, z: f64) -> f64 {
        match self.term {
            // log σ(z) = −softplus(−z)
            DiscriminatorTerm::LogD => -softplus(-z),
            // −log(1 − σ(z)) = softplus(z)
            DiscriminatorTerm::NegLogOneMinusD => softplus(z),
        }
    }

    /// Per-pair rewards from the discriminator's logits and, for the intention GAN, the
    /// predictor's log p(i | s, a) (None: GAIL).
    pub fn rewards(
        &self,
        logits: &[f64],
        log_p: Option<&[f64]>,
    ) -> Result<Vec<f64>, ImitationError> {
        if let Some(lp) = log_p.filter(|lp| lp.len() != logits.len()) {
            return Err(ImitationError::Mismatch(format!(
                "{} log-probabilities for {} logits",
                lp.len(),
                logits.len()
            )));
        }
        Ok(logits
            .iter()
            .enumerate()
            .map(|(k, &z)| {
                self.discriminator_term(z) + log_p.map_or(0.0, |lp| self.lambda_intention * lp[k])
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn both_terms_grow_with_d_and_keep_their_sign(z in -50.0f64..50.0, dz in 0.01f64..5.0) {
            for term in [DiscriminatorTerm::LogD, DiscriminatorTerm::NegLogOneMinusD] {
                let r = GeneratorReward { term, lambda_intention: 0.0 };
                let (a, b) = (r.discriminator_term(z), r.discriminator_term(z + dz));
                prop_assert!(b > a, "{term:?} must grow with D");
                prop_assert!(a.is_finite());
                match term {
                    DiscriminatorTerm::LogD => prop_assert!(a <= 0.0),
                    DiscriminatorTerm::NegLogOneMinusD => prop_assert!(a >= 0.0),
                }
            }
        }
    }

    #[test]
    fn the_terms_are_the_logs_of_d_and_the_intention_cost_adds() {
        let z: f64 = 0.7;
        let d = 1.0 / (1.0 + (-z).exp());
        let log_d = GeneratorReward {
            term: DiscriminatorTerm::LogD,
            lambda_intention: 0.5,
        };
        let r = log_d.rewards(&[z], Some(&[-0.2])).expect("rewards");
        assert!((r[0] - (d.ln() - 0.1)).abs() < 1e-12);
        let pos = GeneratorReward::default()
            .rewards(&[z], None)
            .expect("rewards");
        assert!((pos[0] + (1.0 - d).ln()).abs() < 1e-12);
        assert!(GeneratorReward::default().rewards(&[z], Some(&[])).is_err());
    }
}
