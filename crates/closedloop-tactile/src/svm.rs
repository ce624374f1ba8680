//! The grasp-stability predictor's classifier (thesis Sec. 4.3.3, after Madry et al.
//! 2014): a linear support vector machine on ST-HMP descriptors.
//!
//! Training solves the dual of the L2-regularised hinge-loss SVM,
//! min_α ½ αᵀQα − 1ᵀα, 0 ≤ α_i ≤ C, Q_ij = y_i y_j x_iᵀx_j, by dual coordinate descent
//! (Hsieh et al. 2008, the liblinear solver): each step minimises exactly over one α_i and
//! keeps w = Σ α_i y_i x_i up to date, so a pass costs one dot product per example. The bias
//! is a constant feature of value 1 (regularised, as in liblinear). Features are
//! standardised with the training set's mean and standard deviation first. It stops when
//! the projected gradient's spread falls below the tolerance.
//!
//! Not here: kernels (the thesis uses a linear one), probability outputs, the folds
//! (`crossval`).

use crate::TactileError;
use crate::moments::{column_moments, standardise};
use closedloop_core::seed::rng_from_seed;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// SVM settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SvmConfig {
    /// Penalty C of a margin violation.
    pub c: f64,
    /// Passes over the data at most.
    pub max_epochs: usize,
    /// Stop when max − min of the projected gradient is below this.
    pub tolerance: f64,
    /// Seed of the coordinate order.
    pub seed: u64,
    /// Weigh each class's margin violations by n / (2 n_class), so that a rare class
    /// (e.g. the few stable grasps of the ball) is not simply outvoted.
    pub balanced: bool,
}

impl Default for SvmConfig {
    fn default() -> Self {
        Self {
            c: 1.0,
            max_epochs: 1000,
            tolerance: 1e-3,
            seed: 0,
            balanced: false,
        }
    }
}

/// A trained linear SVM: decision f(x) = w · z(x) + b on standardised features z.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearSvm {
    /// Weights on the standardised features.
    pub w: Vec<f64>,
    /// Bias.
    pub b: f64,
    /// Training mean of each feature.
    pub mean: Vec<f64>,
    /// Training standard deviation of each feature (1 where it was 0).
    pub scale: Vec<f64>,
    /// Passes the solver made.
    pub epochs: usize,
}

impl LinearSvm {
    /// Trains on rows `x` with labels `y` (true: stable grasp).
    pub fn fit(x: &[Vec<f64>], y: &[bool], cfg: &SvmConfig) -> Result<Self, TactileError> {
        let dim = check(x, y)?;
        if cfg.c.is_nan() || cfg.c <= 0.0 {
            return Err(TactileError::Config(format!(
                "C must be positive, got {}",
                cfg.c
            )));
        }
        let (pos, neg) = (
            y.iter().filter(|v| **v).count(),
            y.iter().filter(|v| !**v).count(),
        );
        if pos == 0 || neg == 0 {
            return Err(TactileError::DegenerateFold(format!(
                "training data of one class only ({pos} stable, {neg} failed)"
            )));
        }
        let (mean, scale) = column_moments(x);
        let z: Vec<Vec<f64>> = x.iter().map(|r| standardise(r, &mean, &scale)).collect();
        let s: Vec<f64> = y.iter().map(|&v| if v { 1.0 } else { -1.0 }).collect();
        // Per-example bound of the dual variable: C, or C n / (2 n_class) when balanced.
        let n = x.len() as f64;
        let bound = |i: usize| match (cfg.balanced, y[i]) {
            (false, _) => cfg.c,
            (true, true) => cfg.c * n / (2.0 * pos as f64),
            (true, false) => cfg.c * n / (2.0 * neg as f64),
        };
        let c: Vec<f64> = (0..x.len()).map(bound).collect();
        // Q_ii = ‖z_i‖² + 1 (the bias feature).
        let qii: Vec<f64> = z.iter().map(|r| dot(r, r) + 1.0).collect();
        let (mut w, mut b) = (vec![0.0; dim], 0.0);
        let mut alpha = vec![0.0; x.len()];
        let mut order: Vec<usize> = (0..x.len()).collect();
        let mut rng = rng_from_seed(cfg.seed);
        let mut epochs = 0;
        while epochs < cfg.max_epochs {
            epochs += 1;
            order.shuffle(&mut rng);
            let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
            for &i in &order {
                let g = s[i] * (dot(&w, &z[i]) + b) - 1.0;
                let pg = if alpha[i] <= 0.0 {
                    g.min(0.0)
                } else if alpha[i] >= c[i] {
                    g.max(0.0)
                } else {
                    g
                };
                hi = hi.max(pg);
                lo = lo.min(pg);
                if pg.abs() > 1e-12 {
                    let old = alpha[i];
                    alpha[i] = (old - g / qii[i]).clamp(0.0, c[i]);
                    let step = (alpha[i] - old) * s[i];
                    for (wj, zj) in w.iter_mut().zip(&z[i]) {
                        *wj += step * zj;
                    }
                    b += step;
                }
            }
            if hi - lo < cfg.tolerance {
                break;
            }
        }
        Ok(Self {
            w,
            b,
            mean,
            scale,
            epochs,
        })
    }

    /// Signed distance-like score; positive predicts a stable grasp.
    pub fn decision(&self, x: &[f64]) -> Result<f64, TactileError> {
        if x.len() != self.w.len() {
            return Err(TactileError::Shape(format!(
                "the SVM was trained on {} features; got {}",
                self.w.len(),
                x.len()
            )));
        }
        Ok(dot(&self.w, &standardise(x, &self.mean, &self.scale)) + self.b)
    }

    /// Predicted label: true for a stable grasp.
    pub fn predict(&self, x: &[f64]) -> Result<bool, TactileError> {
        Ok(self.decision(x)? > 0.0)
    }

    /// Fraction of `x` predicted as `y`.
    pub fn accuracy(&self, x: &[Vec<f64>], y: &[bool]) -> Result<f64, TactileError> {
        check(x, y)?;
        let mut right = 0;
        for (r, &l) in x.iter().zip(y) {
            right += usize::from(self.predict(r)? == l);
        }
        Ok(right as f64 / x.len() as f64)
    }
}

/// Feature count of `x`, after checking it is non-empty, rectangular and labelled.
fn check(x: &[Vec<f64>], y: &[bool]) -> Result<usize, TactileError> {
    if x.is_empty() || x.len() != y.len() {
        return Err(TactileError::Shape(format!(
            "{} examples with {} labels",
            x.len(),
            y.len()
        )));
    }
    let dim = x[0].len();
    if let Some(i) = x.iter().position(|r| r.len() != dim) {
        return Err(TactileError::Shape(format!(
            "example {i} has {} features, example 0 has {dim}",
            x[i].len()
        )));
    }
    if let Some(i) = x.iter().position(|r| r.iter().any(|v| !v.is_finite())) {
        return Err(TactileError::Shape(format!(
            "example {i} has a non-finite feature"
        )));
    }
    Ok(dim)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
#[path = "svm_tests.rs"]
mod tests;
