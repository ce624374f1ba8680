//! `train tcn --resume`: the run folder's `state/` (rewritten after every validation) holds
//! closedloop-tcn's `TrainSnapshot` — the model being trained, both selections so far,
//! Adam's moments, the batch generator, the step and the curve — with the run's settings;
//! a resumed run ends with the same validation points and selected nets as the
//! uninterrupted one, losing at most the steps since the last validation.

pub use super::ppo_resume::check_same_json as check_same;
use super::ppo_resume::{from_hex, to_hex};
use anyhow::{Context, Result, bail};
use closedloop_data::{Checkpoint, RunDir};
use closedloop_nets::NamedTensors;
use closedloop_tcn::train_resume::{TrainProgress, TrainSnapshot};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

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

fn state_dir(run: &RunDir) -> PathBuf {
    run.path().join("state")
}

/// Writes `state/` atomically.
pub fn save(run: &RunDir, settings: &serde_json::Value, snap: &TrainSnapshot) -> Result<()> {
    let mut tensors = NamedTensors::new();
    let parts = [
        Some(&snap.model),
        Some(&snap.best_loss),
        snap.best_classification.as_ref(),
    ];
    for (part, t) in PARTS.iter().zip(parts) {
        for (name, v) in t.into_iter().flatten() {
            tensors.insert(format!("{part}/{name}"), v.clone());
        }
    }
    let saved = SavedTcnRun {
        settings: settings.clone(),
        progress: snap.progress.clone(),
        optimizer_hex: to_hex(&snap.optimizer),
    };
    Checkpoint::save(
        &state_dir(run),
        &tensors,
        &serde_json::to_value(&saved)?,
        &serde_json::json!({}),
    )?;
    Ok(())
}

/// Reads `state/`; a missing run or state is an error that says why.
pub fn load(run: &RunDir) -> Result<(serde_json::Value, TrainSnapshot)> {
    let dir = state_dir(run);
    if !run.path().is_dir() {
        bail!(
            "--resume: there is no run folder {} to resume",
            run.path().display()
        );
    }
    if !dir.is_dir() {
        bail!(
            "--resume: {} has no state/ (a run saves it at every validation; this one was \
             stopped before its first or written by an older closedloop)",
            run.path().display()
        );
    }
    let ck = Checkpoint::load(&dir)?;
    let saved: SavedTcnRun = serde_json::from_value(ck.config.clone())
        .with_context(|| format!("{}: not a TCN run state", dir.display()))?;
    let mut parts: [NamedTensors; 3] = Default::default();
    for (name, v) in ck.tensors {
        let Some((part, rest)) = name.split_once('/') else {
            bail!("{}: unexpected tensor '{name}'", dir.display());
        };
        let k = PARTS
            .iter()
            .position(|p| *p == part)
            .with_context(|| format!("{}: unexpected tensor '{name}'", dir.display()))?;
        parts[k].insert(rest.to_string(), v);
    }
    let [model, best_loss, best_classification] = parts;
    let snap = TrainSnapshot {
        optimizer: from_hex(&saved.optimizer_hex, &dir)?,
        progress: saved.progress,
        model,
        best_loss,
        best_classification: (!best_classification.is_empty()).then_some(best_classification),
    };
    Ok((saved.settings, snap))
}
