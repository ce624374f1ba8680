//! A learner's complete state between two iterations, as plain data, so that a killed run
//! continues exactly where its last save left it: the nets' values, the optimiser's moments
//! (Burn's record, keyed by parameter id — the ids are saved with the values and given back
//! to the resumed nets), the observation normaliser, every agent's running episode and
//! exploration-noise generator, the minibatch-order generator and the counters.
//!
//! Not here: the environments' own states (the caller saves them with
//! [`closedloop_core::Env::get_state`]) and files (closedloop-data).

use crate::RlError;
use crate::agent::ActorCritic;
use crate::normalizer::ObsNormalizer;
use crate::rollout::AgentState;
use burn::optim::ModuleOptimizer;
use closedloop_nets::NamedTensors;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The learner's state besides its nets' values and optimiser moments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnerState {
    /// Iterations completed.
    pub iteration: usize,
    /// Environment steps collected.
    pub env_steps: usize,
    /// Observation normaliser (f64, exactly).
    pub normalizer: ObsNormalizer,
    /// Each agent's running episode (empty before the first iteration).
    pub agents: Vec<AgentState>,
    /// Each agent's exploration-noise generator.
    pub noise_rngs: Vec<ChaCha8Rng>,
    /// The minibatch-order generator.
    pub shuffle_rng: ChaCha8Rng,
    /// The actor-critic's parameter ids in visiting order (the optimiser's keys).
    pub param_ids: Vec<u64>,
    /// PPO: the current (possibly KL-adapted) step size.
    pub learning_rate: Option<f64>,
    /// PPO: whether the normaliser was frozen by a warm start.
    pub normalizer_frozen: bool,
}

/// Everything [`crate::OnPolicy::restore`] needs.
#[derive(Debug, Clone)]
pub struct Snapshot {
    /// Counters, generators, normaliser, agents.
    pub state: LearnerState,
    /// The actor-critic's parameter values (f32, as trained).
    pub tensors: NamedTensors,
    /// The optimiser's record (Burn's burnpack bytes).
    pub optimizer: Vec<u8>,
}

/// The model's parameter ids in visiting order.
pub(crate) fn param_ids(model: &ActorCritic) -> Vec<u64> {
    closedloop_nets::train_state::param_ids(model)
}

/// `model` with its parameters' ids replaced by `ids` (visiting order).
pub(crate) fn with_param_ids(model: ActorCritic, ids: &[u64]) -> Result<ActorCritic, RlError> {
    Ok(closedloop_nets::train_state::with_param_ids(model, ids)?)
}

/// The optimiser's record as bytes.
pub(crate) fn optimizer_bytes(optim: &ModuleOptimizer) -> Result<Vec<u8>, RlError> {
    Ok(closedloop_nets::train_state::optimizer_bytes(optim)?)
}

/// `optim` with the record `bytes` loaded.
pub(crate) fn optimizer_from(
    optim: ModuleOptimizer,
    bytes: &[u8],
) -> Result<ModuleOptimizer, RlError> {
    Ok(closedloop_nets::train_state::optimizer_from(optim, bytes)?)
}
