//! An adversarial run's exact state between two iterations, so that a killed
//! `train gail|intention-gan` continues as the uninterrupted run would: the generator
//! (closedloop-rl's learner snapshot), each judge's net with its parameter ids, Adam's
//! record, input statistics and minibatch generator, every env's state (the task's episode
//! values and the intention included) and the iteration counter.
//!
//! Not here: files (the CLI writes them), the expert pairs (read again from the
//! demonstrations), the reward slot (rebuilt from the judges).

use crate::ImitationError;
use burn::module::Module;
use burn::optim::ModuleOptimizer;
use closedloop_core::EnvState;
use closedloop_core::seed::Rng;
use closedloop_nets::train_state::{optimizer_bytes, optimizer_from, param_ids, with_param_ids};
use closedloop_nets::{NamedTensors, load_named, named_tensors};
use closedloop_rl::ObsNormalizer;
use serde::{Deserialize, Serialize};

/// A judge's (discriminator's or intention predictor's) state besides its tensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JudgeState {
    /// Input statistics.
    pub norm: ObsNormalizer,
    /// Minibatch generator.
    pub rng: Rng,
    /// The net's parameter ids in visiting order (the optimiser's keys).
    pub param_ids: Vec<u64>,
}

/// Everything a judge needs to continue.
#[derive(Debug, Clone)]
pub struct JudgeSnapshot {
    /// Statistics, generator, ids.
    pub state: JudgeState,
    /// The net's values.
    pub tensors: NamedTensors,
    /// Adam's record.
    pub optimizer: Vec<u8>,
}

/// Everything a [`crate::gan::GanRun`] needs to continue.
#[derive(Debug, Clone)]
pub struct GanSnapshot {
    /// Iterations done.
    pub iteration: usize,
    /// The generator.
    pub generator: closedloop_rl::resume::Snapshot,
    /// The discriminator.
    pub discriminator: JudgeSnapshot,
    /// The intention predictor (intention-GAN only).
    pub predictor: Option<JudgeSnapshot>,
    /// Every generator env's state, in order.
    pub envs: Vec<EnvState>,
}

/// A judge's snapshot from its parts.
pub(crate) fn snapshot_judge<M: Module + burn::store::ModuleSnapshot>(
    net: &M,
    optim: &ModuleOptimizer,
    norm: &ObsNormalizer,
    rng: &Rng,
) -> Result<JudgeSnapshot, ImitationError> {
    Ok(JudgeSnapshot {
        state: JudgeState {
            norm: norm.clone(),
            rng: rng.clone(),
            param_ids: param_ids(net),
        },
        tensors: named_tensors(net)?,
        optimizer: optimizer_bytes(optim)?,
    })
}

/// A judge's net and optimiser with `snap` loaded (statistics and generator are the
/// caller's to set from `snap.state`).
pub(crate) fn restore_judge<M: Module + burn::store::ModuleSnapshot>(
    net: M,
    optim: ModuleOptimizer,
    snap: &JudgeSnapshot,
) -> Result<(M, ModuleOptimizer), ImitationError> {
    let net = with_param_ids(load_named(net, &snap.tensors)?, &snap.state.param_ids)?;
    Ok((net, optimizer_from(optim, &snap.optimizer)?))
}
