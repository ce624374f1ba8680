//! `train tcn --resume`: the run folder's `state/` (rewritten after every validation) holds
//! closedloop-tcn's `TrainSnapshot` — the model being trained, both selections so far,
//! Adam's moments, the batch generator, the step and the curve — with the run's settings;
//! a resumed run ends with the same validation points and selected nets as the
//! uninterrupted one, losing at most the steps since the last validation.

pub use super::run_state::check_same_json as check_same;
use super::run_state::{from_hex, load_parts, save_parts, to_hex};
use anyhow::{Context, Result};
use closedloop_data::RunDir;
use closedloop_nets::NamedTensors;
use closedloop_tcn::train_resume::{TrainProgress, TrainSnapshot};
use serde::{Deserialize, Serialize};

/// What `state/config.json` holds besides the tensors.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedTcnRun {
    /// The training settings, data and backend (must not change on resume).
    pub settings: serde_json::Value,
    /// Counters, generator, selections.
    pub progress: TrainProgress,
    /// Adam's record, hex-encoded.
    pub optimizer_hex: String,
}

const PARTS: [&str; 3] = ["model", "best_loss", "best_classification"];

/// Writes `state/` atomically.
pub fn save(run: &RunDir, settings: &serde_json::Value, snap: &TrainSnapshot) -> Result<()> {
    let saved = SavedTcnRun {
        settings: settings.clone(),
        progress: snap.progress.clone(),
        optimizer_hex: to_hex(&snap.optimizer),
    };
    let parts = [
        (PARTS[0], Some(&snap.model)),
        (PARTS[1], Some(&snap.best_loss)),
        (PARTS[2], snap.best_classification.as_ref()),
    ];
    save_parts(run, &parts, &serde_json::to_value(&saved)?)
}

/// Reads `state/`; a missing run or state is an error that says why.
pub fn load(run: &RunDir) -> Result<(serde_json::Value, TrainSnapshot)> {
    let (dir, config, parts) = load_parts(run, &PARTS, "at every validation")?;
    let saved: SavedTcnRun = serde_json::from_value(config)
        .with_context(|| format!("{}: not a TCN run state", dir.display()))?;
    let [model, best_loss, best_classification]: [NamedTensors; 3] = parts
        .try_into()
        .map_err(|_| anyhow::anyhow!("{}: damaged state", dir.display()))?;
    Ok((
        saved.settings,
        TrainSnapshot {
            optimizer: from_hex(&saved.optimizer_hex, &dir)?,
            progress: saved.progress,
            model,
            best_loss,
            best_classification: (!best_classification.is_empty()).then_some(best_classification),
        },
    ))
}
