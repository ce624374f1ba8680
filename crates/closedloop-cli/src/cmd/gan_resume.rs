//! `train gail|intention-gan --resume`: the run folder's `state/` (rewritten after every
//! iteration) holds closedloop-imitation's `GanSnapshot` — the generator's learner state,
//! both judges' nets, Adam records, statistics and generators, every env's state (with its
//! episode's targets or statistics and intention) — and the run's settings; a resumed run
//! ends with the same diagnostics and weights as the uninterrupted one, losing at most the
//! iteration in progress.

use super::run_state::{from_hex, load_parts, save_parts, to_hex};
use anyhow::{Context, Result};
use closedloop_core::EnvState;
use closedloop_data::RunDir;
use closedloop_imitation::resume::{GanSnapshot, JudgeSnapshot, JudgeState};
use closedloop_nets::NamedTensors;
use closedloop_rl::resume::{LearnerState, Snapshot};
use serde::{Deserialize, Serialize};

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

/// Writes `state/` atomically.
pub fn save(run: &RunDir, settings: &serde_json::Value, snap: &GanSnapshot) -> Result<()> {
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
    let parts = [
        (PARTS[0], Some(&snap.generator.tensors)),
        (PARTS[1], Some(&snap.discriminator.tensors)),
        (PARTS[2], snap.predictor.as_ref().map(|p| &p.tensors)),
    ];
    save_parts(run, &parts, &serde_json::to_value(&saved)?)
}

/// Reads `state/`; a missing run or state is an error that says why.
pub fn load(run: &RunDir) -> Result<(serde_json::Value, GanSnapshot)> {
    let (dir, config, parts) = load_parts(run, &PARTS, "after every iteration")?;
    let saved: SavedGanRun = serde_json::from_value(config)
        .with_context(|| format!("{}: not a GAIL / intention-GAN run state", dir.display()))?;
    let [generator, discriminator, predictor]: [NamedTensors; 3] = parts
        .try_into()
        .map_err(|_| anyhow::anyhow!("{}: damaged state", dir.display()))?;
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
