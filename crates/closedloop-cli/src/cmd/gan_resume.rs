//! `train gail|intention-gan --resume`: the run folder's `state/` (rewritten after every
//! iteration) holds closedloop-imitation's `GanSnapshot` — the generator's learner state,
//! both judges' nets, Adam records, statistics and generators, every env's state (with its
//! episode's targets or statistics and intention) — and the run's settings; a resumed run
//! ends with the same diagnostics and weights as the uninterrupted one, losing at most the
//! iteration in progress.

use super::ppo_resume::{from_hex, to_hex};
use anyhow::{Context, Result, bail};
use closedloop_core::EnvState;
use closedloop_data::{Checkpoint, RunDir};
use closedloop_imitation::resume::{GanSnapshot, JudgeSnapshot, JudgeState};
use closedloop_nets::NamedTensors;
use closedloop_rl::resume::{LearnerState, Snapshot};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What `state/config.json` holds besides the tensors.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedGanRun {
    /// The settings, task and data (must not change on resume).
    pub settings: serde_json::Value,
    /// Iterations done.
    pub iteration: usize,
    /// The generator's learner state.
    pub generator: LearnerState,
    /// The discriminator's statistics, generator and ids.
    pub discriminator: JudgeState,
    /// The intention predictor's, when there is one.
    pub predictor: Option<JudgeState>,
    /// Every env's state.
    pub envs: Vec<EnvState>,
    /// The three Adam records (generator, discriminator, predictor), hex-encoded.
    pub optimizers_hex: [String; 3],
}

const PARTS: [&str; 3] = ["generator", "discriminator", "predictor"];

fn state_dir(run: &RunDir) -> PathBuf {
    run.path().join("state")
}

/// Writes `state/` atomically.
pub fn save(run: &RunDir, settings: &serde_json::Value, snap: &GanSnapshot) -> Result<()> {
    let mut tensors = NamedTensors::new();
    let parts = [
        Some(&snap.generator.tensors),
        Some(&snap.discriminator.tensors),
        snap.predictor.as_ref().map(|p| &p.tensors),
    ];
    for (part, t) in PARTS.iter().zip(parts) {
        for (name, v) in t.into_iter().flatten() {
            tensors.insert(format!("{part}/{name}"), v.clone());
        }
    }
    let saved = SavedGanRun {
        settings: settings.clone(),
        iteration: snap.iteration,
        generator: snap.generator.state.clone(),
        discriminator: snap.discriminator.state.clone(),
        predictor: snap.predictor.as_ref().map(|p| p.state.clone()),
        envs: snap.envs.clone(),
        optimizers_hex: [
            to_hex(&snap.generator.optimizer),
            to_hex(&snap.discriminator.optimizer),
            snap.predictor
                .as_ref()
                .map_or(String::new(), |p| to_hex(&p.optimizer)),
        ],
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
pub fn load(run: &RunDir) -> Result<(serde_json::Value, GanSnapshot)> {
    let dir = state_dir(run);
    if !run.path().is_dir() {
        bail!(
            "--resume: there is no run folder {} to resume",
            run.path().display()
        );
    }
    if !dir.is_dir() {
        bail!(
            "--resume: {} has no state/ (a run saves it after every iteration; this one was \
             stopped before its first or written by an older closedloop)",
            run.path().display()
        );
    }
    let ck = Checkpoint::load(&dir)?;
    let saved: SavedGanRun = serde_json::from_value(ck.config.clone())
        .with_context(|| format!("{}: not a GAIL / intention-GAN run state", dir.display()))?;
    let mut parts: [NamedTensors; 3] = Default::default();
    for (name, v) in ck.tensors {
        let k = name
            .split_once('/')
            .and_then(|(part, _)| PARTS.iter().position(|p| *p == part))
            .with_context(|| format!("{}: unexpected tensor '{name}'", dir.display()))?;
        let rest = name[PARTS[k].len() + 1..].to_string();
        parts[k].insert(rest, v);
    }
    let [generator, discriminator, predictor] = parts;
    let [g_hex, d_hex, p_hex] = &saved.optimizers_hex;
    let snap = GanSnapshot {
        iteration: saved.iteration,
        generator: Snapshot {
            state: saved.generator,
            tensors: generator,
            optimizer: from_hex(g_hex, &dir)?,
        },
        discriminator: JudgeSnapshot {
            state: saved.discriminator,
            tensors: discriminator,
            optimizer: from_hex(d_hex, &dir)?,
        },
        predictor: match saved.predictor {
            Some(state) => Some(JudgeSnapshot {
                state,
                tensors: predictor,
                optimizer: from_hex(p_hex, &dir)?,
            }),
            None => None,
        },
        envs: saved.envs,
    };
    Ok((saved.settings, snap))
}
