//! A TCN training run's exact state at a validation point, so that a killed `train` goes on
//! where its last save left it and ends as the uninterrupted run would: the nets' values
//! and parameter ids, Adam's moments, the batch generator, the step, the learning curve and
//! both model selections so far.
//!
//! The validation batches are not saved: they are drawn again from the seed. Writing the
//! snapshot is the caller's (closedloop-data).

use crate::train::EvalPoint;
use closedloop_core::seed::Rng;
use closedloop_nets::NamedTensors;
use serde::{Deserialize, Serialize};

/// Counters, generator and selections of a run (everything but tensors and the optimiser).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainProgress {
    /// Optimiser steps done.
    pub step: usize,
    /// The training-batch generator after `step` batches.
    pub rng: Rng,
    /// Validation points so far.
    pub curve: Vec<EvalPoint>,
    /// Lowest validation loss so far and its step.
    pub best_loss: (f64, usize),
    /// Lowest validation classification error so far and its step (none when the
    /// validation data have no labels).
    pub best_classification: Option<(f64, usize)>,
    /// Seconds spent in forward + backward so far.
    pub train_s: f64,
    /// Images through forward + backward so far.
    pub train_images: usize,
    /// Wall time of the run so far (s).
    pub wall_s: f64,
    /// The model's parameter ids in visiting order (the optimiser's keys).
    pub param_ids: Vec<u64>,
}

/// Everything a resumed run needs.
#[derive(Debug, Clone)]
pub struct TrainSnapshot {
    /// Counters, generator, selections.
    pub progress: TrainProgress,
    /// The model being trained (TCN and, for shuffle & learn, the order classifier).
    pub model: NamedTensors,
    /// The TCN of the lowest validation loss.
    pub best_loss: NamedTensors,
    /// The TCN of the lowest validation classification error, when labelled.
    pub best_classification: Option<NamedTensors>,
    /// Adam's record (Burn's bytes).
    pub optimizer: Vec<u8>,
}
