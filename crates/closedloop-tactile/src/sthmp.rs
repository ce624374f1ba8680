//! Spatio-temporal hierarchical matching pursuit, ST-HMP (thesis Sec. 4.3.3; Madry et al.
//! 2014): a tactile sequence becomes one descriptor by
//!
//! 1. coding every p × p patch of every frame's tactile image by OMP against a learned
//!    dictionary of M codewords (`omp`, `ksvd`);
//! 2. spatial pyramid max-pooling: on each level l the patch grid is cut into l × l cells
//!    and a cell's feature is the element-wise max of |x| over its patches,
//!    F(C_s) = (max_j |x_j1|, …, max_j |x_jM|); S = Σ l² cells over the levels;
//! 3. temporal pyramid max-pooling of those per-frame HMP features: on each level l the
//!    sequence is cut into l sub-sequences and each is max-pooled; T = Σ l cells;
//! 4. concatenation of all S × T cells of M values, per sensor (fingertip), so a sequence
//!    from n fingertips gives n × S × T × M values.
//!
//! Non-tactile signals (force-torque, finger angles) are pooled with the same temporal
//! pyramid ([`temporal_pool`], max of the raw values) so they can be concatenated.
//!
//! Not here: HMP's second layer (the thesis uses one), the classifier (`svm`).

use crate::TactileError;
use crate::image::{SIDE, patches};
use crate::omp::OmpCoder;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// ST-HMP settings; the defaults are ours (the thesis gives no pyramid sizes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StHmpConfig {
    /// Patch side p (the dictionary's codewords have p² values).
    pub patch: usize,
    /// Sparsity K of each patch's code.
    pub sparsity: usize,
    /// Spatial pyramid levels (cells per side on each level).
    pub spatial_levels: Vec<usize>,
    /// Temporal pyramid levels (sub-sequences on each level).
    pub temporal_levels: Vec<usize>,
}

impl Default for StHmpConfig {
    fn default() -> Self {
        Self {
            patch: 3,
            sparsity: 3,
            spatial_levels: vec![1, 2],
            temporal_levels: vec![1, 2, 4],
        }
    }
}

/// One sequence: `frames[t][sensor]` is a row-major `SIDE × SIDE` tactile image.
pub type TactileSequence = [Vec<Vec<f64>>];

/// The ST-HMP feature extractor of one dictionary.
#[derive(Debug, Clone)]
pub struct StHmp {
    coder: OmpCoder,
    cfg: StHmpConfig,
}

impl StHmp {
    /// An extractor coding with `coder`, whose codewords must be `patch²` long.
    pub fn new(coder: OmpCoder, cfg: StHmpConfig) -> Result<Self, TactileError> {
        if cfg.patch == 0 || cfg.patch > SIDE {
            return Err(TactileError::Config(format!(
                "patch side {} does not fit a {SIDE} × {SIDE} tactile image",
                cfg.patch
            )));
        }
        if coder.patch_len() != cfg.patch * cfg.patch {
            return Err(TactileError::PatchSize {
                dictionary: coder.patch_len(),
                patches: cfg.patch * cfg.patch,
            });
        }
        let positions = SIDE - cfg.patch + 1;
        if cfg.spatial_levels.is_empty() || cfg.temporal_levels.is_empty() {
            return Err(TactileError::Config("empty pyramid".into()));
        }
        if let Some(&l) = cfg
            .spatial_levels
            .iter()
            .find(|&&l| l == 0 || l > positions)
        {
            return Err(TactileError::Config(format!(
                "spatial level {l} needs 1 to {positions} cells per side ({positions} patch positions)"
            )));
        }
        if cfg.temporal_levels.contains(&0) {
            return Err(TactileError::Config("temporal level 0".into()));
        }
        Ok(Self { coder, cfg })
    }

    /// The settings.
    pub fn config(&self) -> &StHmpConfig {
        &self.cfg
    }

    /// The sparse coder (and its dictionary).
    pub fn coder(&self) -> &OmpCoder {
        &self.coder
    }

    /// Spatial cells S.
    pub fn spatial_cells(&self) -> usize {
        self.cfg.spatial_levels.iter().map(|l| l * l).sum()
    }

    /// Temporal cells T.
    pub fn temporal_cells(&self) -> usize {
        self.cfg.temporal_levels.iter().sum()
    }

    /// Descriptor length for `sensors` fingertips: sensors × S × T × M.
    pub fn descriptor_len(&self, sensors: usize) -> usize {
        sensors * self.spatial_cells() * self.temporal_cells() * self.coder.atoms()
    }

    /// HMP features of one image: S × M values, cell-major (levels in order, cells
    /// row-major within a level).
    pub fn hmp(&self, image: &[f64]) -> Result<Vec<f64>, TactileError> {
        let (ps, n) = patches(image, self.cfg.patch)?;
        let m = self.coder.atoms();
        let mut out: Vec<f64> = vec![0.0; self.spatial_cells() * m];
        // Each patch is coded once; every pyramid level pools the same codes.
        let codes = ps
            .iter()
            .map(|patch| self.coder.encode(patch, self.cfg.sparsity))
            .collect::<Result<Vec<_>, _>>()?;
        let mut base = 0;
        for &l in &self.cfg.spatial_levels {
            for (i, code) in codes.iter().enumerate() {
                let (r, c) = (i / n, i % n);
                let cell = (r * l / n) * l + c * l / n;
                for (&a, v) in code.atoms.iter().zip(&code.values) {
                    let slot = &mut out[(base + cell) * m + a];
                    *slot = (*slot).max(v.abs());
                }
            }
            base += l * l;
        }
        Ok(out)
    }

    /// The ST-HMP descriptor of a sequence (`frames[t][sensor]`): per sensor, T temporal
    /// cells of S × M values, sensors concatenated.
    pub fn describe(&self, frames: &TactileSequence) -> Result<Vec<f64>, TactileError> {
        let sensors = frames.first().map_or(0, Vec::len);
        if sensors == 0 {
            return Err(TactileError::Shape(
                "a sequence without frames or sensors".into(),
            ));
        }
        if let Some(t) = frames.iter().position(|f| f.len() != sensors) {
            return Err(TactileError::Shape(format!(
                "frame {t} has {} sensors, frame 0 has {sensors}",
                frames[t].len()
            )));
        }
        let mut out = Vec::with_capacity(self.descriptor_len(sensors));
        for s in 0..sensors {
            let per_frame = frames
                .iter()
                .map(|f| self.hmp(&f[s]))
                .collect::<Result<Vec<_>, _>>()?;
            out.extend(temporal_pool(&self.cfg.temporal_levels, &per_frame)?);
        }
        Ok(out)
    }
}

/// Temporal pyramid max-pooling of per-frame feature vectors (all of one length F):
/// T × F values, levels in order, sub-sequences in time order. Frame t lies in cell
/// ⌊t l / n⌋ of level l, so every cell is non-empty when n ≥ l.
pub fn temporal_pool(levels: &[usize], frames: &[Vec<f64>]) -> Result<Vec<f64>, TactileError> {
    let n = frames.len();
    let finest = levels.iter().copied().max().unwrap_or(0);
    if n < finest || n == 0 {
        return Err(TactileError::SequenceTooShort {
            frames: n,
            cells: finest.max(1),
        });
    }
    let f = frames[0].len();
    if let Some(t) = frames.iter().position(|v| v.len() != f) {
        return Err(TactileError::Shape(format!(
            "frame {t} has {} features, frame 0 has {f}",
            frames[t].len()
        )));
    }
    let mut out = Vec::with_capacity(levels.iter().sum::<usize>() * f);
    for &l in levels {
        let mut cells = vec![f64::NEG_INFINITY; l * f];
        for (t, v) in frames.iter().enumerate() {
            let cell = t * l / n;
            for (slot, x) in cells[cell * f..(cell + 1) * f].iter_mut().zip(v) {
                *slot = slot.max(*x);
            }
        }
        out.extend(cells);
    }
    Ok(out)
}

/// Every p × p patch of every image of `sequences` as the columns of one H × N matrix
/// (H = p²), the training set of the dictionary.
pub fn training_patches(
    sequences: &[&TactileSequence],
    p: usize,
) -> Result<DMatrix<f64>, TactileError> {
    let mut cols: Vec<f64> = Vec::new();
    let mut n = 0;
    for seq in sequences {
        for frame in seq.iter() {
            for image in frame {
                let (ps, _) = patches(image, p)?;
                n += ps.len();
                for patch in ps {
                    cols.extend(patch);
                }
            }
        }
    }
    Ok(DMatrix::from_column_slice(p * p, n, &cols))
}

#[cfg(test)]
#[path = "sthmp_tests.rs"]
mod tests;
