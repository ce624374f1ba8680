//! A grasp's feature vector (Sec. 4.3.3, 4.5.1): the ST-HMP descriptor of its three
//! fingertips' tactile sequences, optionally followed by the temporal pyramid of its
//! non-tactile signals (wrist force-torque, finger angles) — the comparison the thesis
//! makes between tactile-only and combined features.
//!
//! [`GraspFeatures`] owns the learned dictionary (K-SVD on the training grasps' patches)
//! and serialises with it, so a predictor trained on one set of grasps describes new ones
//! the same way. Not here: the classifier (`svm`), the simulator (`hand`).

use crate::TactileError;
use crate::image::{ELECTRODES, SIDE, tactile_image};
use crate::ksvd::{KsvdConfig, learn};
use crate::omp::OmpCoder;
use crate::sthmp::{StHmp, StHmpConfig, temporal_pool, training_patches};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// One grasp's recorded window: per frame, the electrode values (fingertip-major,
/// `sensors × ELECTRODES`) and the non-tactile values.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GraspSequence {
    /// Electrode values per frame.
    pub tactile: Vec<Vec<f64>>,
    /// Non-tactile values per frame.
    pub state: Vec<Vec<f64>>,
}

impl GraspSequence {
    /// Frames.
    pub fn len(&self) -> usize {
        self.tactile.len()
    }

    /// Whether no frame was recorded.
    pub fn is_empty(&self) -> bool {
        self.tactile.is_empty()
    }

    /// Splits off the frames from `at` on (as `Vec::split_off`).
    pub fn split_off(&mut self, at: usize) -> Self {
        Self {
            tactile: self.tactile.split_off(at),
            state: self.state.split_off(at.min(self.state.len())),
        }
    }

    /// Keeps the first `n` frames.
    pub fn truncate(&mut self, n: usize) {
        self.tactile.truncate(n);
        self.state.truncate(n);
    }

    /// The mean over the window of every electrode value, then of every non-tactile value.
    pub fn window_means(&self) -> Vec<f64> {
        let n = self.len().max(1) as f64;
        let width =
            self.tactile.first().map_or(0, Vec::len) + self.state.first().map_or(0, Vec::len);
        let mut out = vec![0.0; width];
        for (t, st) in self.tactile.iter().zip(&self.state) {
            for (o, v) in out.iter_mut().zip(t.iter().chain(st)) {
                *o += v / n;
            }
        }
        out
    }

    /// The tactile images, `frames[t][sensor]` (5 × 5 row-major each).
    pub fn images(&self) -> Result<Vec<Vec<Vec<f64>>>, TactileError> {
        self.tactile
            .iter()
            .enumerate()
            .map(|(t, row)| {
                if row.is_empty() || !row.len().is_multiple_of(ELECTRODES) {
                    return Err(TactileError::Shape(format!(
                        "frame {t} has {} electrode values, not a multiple of {ELECTRODES}",
                        row.len()
                    )));
                }
                row.chunks(ELECTRODES)
                    .map(|e| tactile_image(e).map(|i| i.to_vec()))
                    .collect()
            })
            .collect()
    }
}

/// Feature settings (defaults: 32 codewords of 3 × 3 patches, sparsity 3, tactile only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspFeatureConfig {
    /// The ST-HMP pyramids, patch side and sparsity.
    pub sthmp: StHmpConfig,
    /// The dictionary learning (its `sparsity` is overridden by the ST-HMP's).
    pub ksvd: KsvdConfig,
    /// Whether the pooled non-tactile signals follow the tactile descriptor.
    pub with_state: bool,
    /// At most this many training patches go into K-SVD (an even subsample of frames).
    pub max_training_patches: usize,
}

impl Default for GraspFeatureConfig {
    fn default() -> Self {
        Self {
            sthmp: StHmpConfig::default(),
            ksvd: KsvdConfig::default(),
            with_state: false,
            max_training_patches: 20_000,
        }
    }
}

/// The learned feature extractor.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "StoredFeatures", into = "StoredFeatures")]
pub struct GraspFeatures {
    cfg: GraspFeatureConfig,
    extractor: StHmp,
    /// How many trailing descriptor values are the pooled non-tactile signals (0 without
    /// them): T × the training grasps' non-tactile width.
    state_len: usize,
    /// K-SVD's reconstruction error after each iteration.
    pub rmse: Vec<f64>,
}

/// The serialised form: settings, the dictionary column-major (p² × M), the history.
#[derive(Serialize, Deserialize)]
struct StoredFeatures {
    config: GraspFeatureConfig,
    patch_len: usize,
    dictionary: Vec<f64>,
    /// Trailing non-tactile descriptor values (absent in files written before it: 0).
    #[serde(default)]
    state_len: usize,
    rmse: Vec<f64>,
}

impl TryFrom<StoredFeatures> for GraspFeatures {
    type Error = TactileError;
    fn try_from(s: StoredFeatures) -> Result<Self, TactileError> {
        if s.patch_len == 0 || !s.dictionary.len().is_multiple_of(s.patch_len) {
            return Err(TactileError::Shape(format!(
                "a dictionary of {} values does not hold codewords of {}",
                s.dictionary.len(),
                s.patch_len
            )));
        }
        let d = DMatrix::from_column_slice(
            s.patch_len,
            s.dictionary.len() / s.patch_len,
            &s.dictionary,
        );
        let extractor = StHmp::new(OmpCoder::new(&d)?, s.config.sthmp.clone())?;
        Ok(Self {
            cfg: s.config,
            extractor,
            state_len: s.state_len,
            rmse: s.rmse,
        })
    }
}

impl From<GraspFeatures> for StoredFeatures {
    fn from(f: GraspFeatures) -> Self {
        let d = f.extractor.coder().dictionary();
        Self {
            patch_len: d.nrows(),
            dictionary: d.as_slice().to_vec(),
            config: f.cfg,
            state_len: f.state_len,
            rmse: f.rmse,
        }
    }
}

impl GraspFeatures {
    /// Learns the dictionary on the patches of `grasps`.
    pub fn learn(
        grasps: &[&GraspSequence],
        cfg: &GraspFeatureConfig,
    ) -> Result<Self, TactileError> {
        if grasps.is_empty() {
            return Err(TactileError::Shape(
                "no grasps to learn a dictionary on".into(),
            ));
        }
        let images = grasps
            .iter()
            .map(|g| g.images())
            .collect::<Result<Vec<_>, _>>()?;
        let p = cfg.sthmp.patch;
        let per_image = (SIDE + 1).saturating_sub(p).pow(2).max(1);
        let total: usize = images
            .iter()
            .map(|s| s.len() * s.first().map_or(0, Vec::len))
            .sum();
        let stride = (total * per_image)
            .div_ceil(cfg.max_training_patches.max(1))
            .max(1);
        let thinned: Vec<Vec<Vec<Vec<f64>>>> = images
            .iter()
            .map(|seq| seq.iter().step_by(stride).cloned().collect())
            .collect();
        let refs: Vec<&[Vec<Vec<f64>>]> = thinned.iter().map(Vec::as_slice).collect();
        let y = training_patches(&refs, p)?;
        let ksvd = KsvdConfig {
            sparsity: cfg.sthmp.sparsity,
            ..cfg.ksvd.clone()
        };
        let learned = learn(&y, &ksvd)?;
        let extractor = StHmp::new(learned.coder, cfg.sthmp.clone())?;
        let state_width = grasps[0].state.first().map_or(0, Vec::len);
        Ok(Self {
            state_len: if cfg.with_state {
                extractor.temporal_cells() * state_width
            } else {
                0
            },
            extractor,
            cfg: cfg.clone(),
            rmse: learned.rmse,
        })
    }

    /// The settings.
    pub fn config(&self) -> &GraspFeatureConfig {
        &self.cfg
    }

    /// The ST-HMP extractor.
    pub fn extractor(&self) -> &StHmp {
        &self.extractor
    }

    /// How many values at the end of a descriptor are the pooled non-tactile signals (0
    /// when the features are tactile only).
    pub fn state_len(&self) -> usize {
        self.state_len
    }

    /// Feature vectors of `grasps`, in order.
    pub fn describe_all(&self, grasps: &[&GraspSequence]) -> Result<Vec<Vec<f64>>, TactileError> {
        grasps.iter().map(|g| self.describe(g)).collect()
    }

    /// Feature vector of one grasp.
    pub fn describe(&self, grasp: &GraspSequence) -> Result<Vec<f64>, TactileError> {
        let mut out = self.extractor.describe(&grasp.images()?)?;
        if self.cfg.with_state {
            if grasp.state.len() != grasp.tactile.len() {
                return Err(TactileError::Shape(format!(
                    "{} tactile frames but {} non-tactile frames",
                    grasp.tactile.len(),
                    grasp.state.len()
                )));
            }
            let pooled = temporal_pool(&self.cfg.sthmp.temporal_levels, &grasp.state)?;
            if self.state_len > 0 && pooled.len() != self.state_len {
                return Err(TactileError::Shape(format!(
                    "the grasp's non-tactile signals pool to {} values; the features were \
                     learned on grasps whose signals pool to {}",
                    pooled.len(),
                    self.state_len
                )));
            }
            out.extend(pooled);
        }
        Ok(out)
    }
}

#[cfg(test)]
#[path = "features_tests.rs"]
mod tests;
