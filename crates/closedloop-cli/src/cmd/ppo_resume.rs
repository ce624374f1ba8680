//! `train ppo|trpo --resume`: the run folder's `state/` (written with `latest/`, every
//! `--save-every` iterations) holds the learner's complete state (closedloop-rl's
//! `resume::Snapshot`: nets, optimiser moments, normaliser, agents, generators, counters),
//! every agent's simulator state and the settings; a resumed run continues bit for bit as
//! the uninterrupted one would, losing at most the iterations since the last save.

use super::run_state::{check_same_json, from_hex, open_state, state_dir, to_hex};
use anyhow::{Context, Result, bail};
use closedloop_core::{Env, EnvState};
use closedloop_data::{Checkpoint, RunDir};
use closedloop_rl::resume::{LearnerState, Snapshot};
use closedloop_rl::{OnPolicy, OnPolicyConfig};
use closedloop_sim::MujocoEnv;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What `state/config.json` holds besides the nets.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedRun {
    /// `ppo` or `trpo` with its settings.
    pub config: OnPolicyConfig,
    /// The task (scene name).
    pub task: String,
    /// The `--effects` file the run trained with, as given.
    pub effects: Option<PathBuf>,
    /// The learner's state.
    pub learner: LearnerState,
    /// Every agent's simulator state, in agent order.
    pub envs: Vec<EnvState>,
    /// The optimiser's record, hex-encoded.
    pub optimizer_hex: String,
}

/// Writes `state/` atomically.
pub fn save(
    run: &RunDir,
    learner: &OnPolicy,
    envs: &[MujocoEnv],
    task: &str,
    effects: Option<&Path>,
) -> Result<()> {
    let snap = learner.snapshot()?;
    let saved = SavedRun {
        config: learner.config(),
        task: task.to_string(),
        effects: effects.map(Path::to_path_buf),
        learner: snap.state,
        envs: envs.iter().map(Env::get_state).collect(),
        optimizer_hex: to_hex(&snap.optimizer),
    };
    Checkpoint::save(
        &state_dir(run),
        &snap.tensors,
        &serde_json::to_value(&saved)?,
        &serde_json::json!({}),
    )?;
    Ok(())
}

/// Reads `state/`; a run without one is an error that says why.
pub fn load(run: &RunDir) -> Result<(SavedRun, Snapshot)> {
    let (dir, ck) = open_state(
        run,
        "with latest/, every --save-every iterations; this one was stopped before its first \
         save",
    )?;
    let saved: SavedRun = serde_json::from_value(ck.config.clone())
        .with_context(|| format!("{}: not a PPO/TRPO run state", dir.display()))?;
    let optimizer = from_hex(&saved.optimizer_hex, &dir)?;
    let snap = Snapshot {
        state: saved.learner.clone(),
        tensors: ck.tensors,
        optimizer,
    };
    Ok((saved, snap))
}

/// Refuses a resume whose settings differ from the run's, naming each difference.
pub fn check_same(saved: &OnPolicyConfig, now: &OnPolicyConfig) -> Result<()> {
    check_same_json(&serde_json::to_value(saved)?, &serde_json::to_value(now)?)
}

/// Puts the learner and the environments back into the saved state.
pub fn restore(
    saved: &SavedRun,
    snap: &Snapshot,
    learner: &mut OnPolicy,
    envs: &mut [MujocoEnv],
) -> Result<()> {
    if saved.envs.len() != envs.len() {
        bail!(
            "the saved run has {} agents, this command {}",
            saved.envs.len(),
            envs.len()
        );
    }
    learner.restore(snap)?;
    for (e, s) in envs.iter_mut().zip(&saved.envs) {
        e.set_state(s)?;
    }
    Ok(())
}
