//! The regrasp policies' inputs (Sec. 4.4.1): the leading principal components of a
//! grasp's features, each in units of its standard deviation over the training grasps.
//!
//! Two sources, chosen per predictor ([`InputSource`]):
//! - `descriptor` — the thesis' choice: PCA of the whole descriptor (ST-HMP, and the
//!   pooled non-tactile signals when the features have them), values as they are;
//! - `state` — PCA of the *standardised* temporal pyramid of the non-tactile signals
//!   (wrist force-torque, finger angles) that a combined descriptor ends with. On our
//!   simulated hand the descriptor's leading components carry almost none of a grasp's
//!   pose error while these carry its tilt, which is what makes our grasps fail
//!   (`docs/results/tactile.md`, `examples/regrasp_linear_ceiling.rs`).
//!
//! Not here: the PCA itself (`pca`), the policies (`regrasp`, `general`).

use crate::TactileError;
use crate::moments::{column_moments, standardise};
use crate::pca::Pca;
use serde::{Deserialize, Serialize};

/// Which part of the descriptor the policies read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputSource {
    /// The whole descriptor (Sec. 4.4.1).
    #[default]
    Descriptor,
    /// The standardised pooled non-tactile signals at the descriptor's end.
    State,
}

impl InputSource {
    /// Parses `descriptor` or `state`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "descriptor" => Some(Self::Descriptor),
            "state" => Some(Self::State),
            _ => None,
        }
    }
}

/// What the policies read and how many components (defaults: the thesis' descriptor, 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PolicyInputConfig {
    /// The descriptor part.
    pub source: InputSource,
    /// Principal components k (5 for the individual policies, 20 for the general one).
    pub components: usize,
}

impl Default for PolicyInputConfig {
    fn default() -> Self {
        Self {
            source: InputSource::Descriptor,
            components: 5,
        }
    }
}

/// The fitted map from a descriptor to the policies' k whitened components.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolicyInputs {
    /// The descriptor part read.
    pub source: InputSource,
    /// Index of the first descriptor value read.
    pub offset: usize,
    /// Per value read: mean and standard deviation it is standardised with (both empty
    /// for the `descriptor` source, which reads values as they are).
    pub mean: Vec<f64>,
    /// See `mean`.
    pub sd: Vec<f64>,
    /// The PCA of the values read.
    pub pca: Pca,
}

impl PolicyInputs {
    /// Fits the inputs on training `descriptors` whose last `state_len` values are the
    /// pooled non-tactile signals (`GraspFeatures::state_len`).
    pub fn fit(
        descriptors: &[Vec<f64>],
        state_len: usize,
        cfg: &PolicyInputConfig,
    ) -> Result<Self, TactileError> {
        let d = descriptors.first().map_or(0, Vec::len);
        match cfg.source {
            InputSource::Descriptor => Ok(Self {
                source: cfg.source,
                offset: 0,
                mean: Vec::new(),
                sd: Vec::new(),
                pca: Pca::fit(descriptors, cfg.components)?,
            }),
            InputSource::State => {
                if state_len == 0 || state_len > d {
                    return Err(TactileError::Config(format!(
                        "the `state` policy input reads the pooled non-tactile signals, but \
                         these {d}-value descriptors have {state_len} of them (learn the \
                         features with the non-tactile signals)"
                    )));
                }
                let offset = d - state_len;
                if let Some(i) = descriptors.iter().position(|x| x.len() != d) {
                    return Err(TactileError::Shape(format!(
                        "descriptor {i} has {} values, descriptor 0 has {d}",
                        descriptors[i].len()
                    )));
                }
                let part: Vec<Vec<f64>> =
                    descriptors.iter().map(|x| x[offset..].to_vec()).collect();
                // A value constant over the training grasps gets scale 1: it stays 0 once centred.
                let (mean, sd) = column_moments(&part);
                let z: Vec<Vec<f64>> = part.iter().map(|x| standardise(x, &mean, &sd)).collect();
                Ok(Self {
                    source: cfg.source,
                    offset,
                    mean,
                    sd,
                    pca: Pca::fit(&z, cfg.components)?,
                })
            }
        }
    }

    /// Components k.
    pub fn dims(&self) -> usize {
        self.pca.dims()
    }

    /// The k whitened components of one grasp's descriptor.
    pub fn components(&self, descriptor: &[f64]) -> Result<Vec<f64>, TactileError> {
        match self.source {
            InputSource::Descriptor => self.pca.transform_whitened(descriptor),
            InputSource::State => {
                let want = self.offset + self.mean.len();
                if descriptor.len() != want {
                    return Err(TactileError::Shape(format!(
                        "the policy inputs were fitted on {want}-value descriptors; got {}",
                        descriptor.len()
                    )));
                }
                let z = standardise(&descriptor[self.offset..], &self.mean, &self.sd);
                self.pca.transform_whitened(&z)
            }
        }
    }
}

#[cfg(test)]
#[path = "policy_input_tests.rs"]
mod tests;
