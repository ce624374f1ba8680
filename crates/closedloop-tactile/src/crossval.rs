//! Stratified k-fold cross-validation of the grasp-stability SVM (thesis Sec. 4.5.1: 5
//! folds per object). Each class's examples are shuffled with the seed and dealt to the
//! folds in turn, so every fold keeps the class balance; fold f is tested on the SVM
//! trained on the other folds.
//!
//! A fold whose training part holds one class only, or a test fold left empty, is refused
//! with [`TactileError::DegenerateFold`] instead of reporting a meaningless accuracy.
//!
//! Not here: nested model selection of C (the thesis gives none).

use crate::TactileError;
use crate::svm::{LinearSvm, SvmConfig};
use closedloop_core::seed::rng_from_seed;
use rand::seq::SliceRandom;
use serde::Serialize;

/// Cross-validation results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossValidation {
    /// Test accuracy of each fold.
    pub fold_accuracy: Vec<f64>,
    /// Correct test predictions over all folds / examples.
    pub accuracy: f64,
    /// Fraction of stable grasps in the data (the accuracy of always answering "stable"
    /// is max(this, 1 − this)).
    pub stable_fraction: f64,
}

/// Fold index of every example (stratified by label, shuffled with `seed`).
pub fn stratified_folds(y: &[bool], folds: usize, seed: u64) -> Result<Vec<usize>, TactileError> {
    if folds < 2 {
        return Err(TactileError::Config(format!(
            "cross-validation needs at least 2 folds, got {folds}"
        )));
    }
    if y.len() < folds {
        return Err(TactileError::DegenerateFold(format!(
            "{} examples cannot fill {folds} folds",
            y.len()
        )));
    }
    let mut rng = rng_from_seed(seed);
    let mut fold = vec![0; y.len()];
    let mut next = 0;
    for class in [true, false] {
        let mut idx: Vec<usize> = (0..y.len()).filter(|&i| y[i] == class).collect();
        idx.shuffle(&mut rng);
        for i in idx {
            fold[i] = next % folds;
            next += 1;
        }
    }
    Ok(fold)
}

/// `folds`-fold stratified cross-validation of a linear SVM on `x`, `y`.
pub fn cross_validate(
    x: &[Vec<f64>],
    y: &[bool],
    folds: usize,
    cfg: &SvmConfig,
) -> Result<CrossValidation, TactileError> {
    if x.len() != y.len() {
        return Err(TactileError::Shape(format!(
            "{} examples with {} labels",
            x.len(),
            y.len()
        )));
    }
    let fold = stratified_folds(y, folds, cfg.seed)?;
    let mut fold_accuracy = Vec::with_capacity(folds);
    let mut right = 0.0;
    for f in 0..folds {
        let (mut tx, mut ty, mut vx, mut vy) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for i in 0..x.len() {
            if fold[i] == f {
                vx.push(x[i].clone());
                vy.push(y[i]);
            } else {
                tx.push(x[i].clone());
                ty.push(y[i]);
            }
        }
        if vx.is_empty() {
            return Err(TactileError::DegenerateFold(format!(
                "test fold {f} is empty"
            )));
        }
        let classes = (ty.iter().any(|v| *v), ty.iter().any(|v| !*v));
        if classes != (true, true) {
            return Err(TactileError::DegenerateFold(format!(
                "the training part of fold {f} holds only {} grasps",
                if classes.0 { "stable" } else { "failed" }
            )));
        }
        let svm = LinearSvm::fit(&tx, &ty, cfg)?;
        let acc = svm.accuracy(&vx, &vy)?;
        right += acc * vx.len() as f64;
        fold_accuracy.push(acc);
    }
    Ok(CrossValidation {
        fold_accuracy,
        accuracy: right / x.len() as f64,
        stable_fraction: y.iter().filter(|v| **v).count() as f64 / y.len() as f64,
    })
}
