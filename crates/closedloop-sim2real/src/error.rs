//! Errors of SimOpt: bad parameters, distributions and realities are named; wrapped errors
//! keep their cause as `source` without repeating it in the message.

use thiserror::Error;

/// Everything that can go wrong in `closedloop-sim2real`.
#[derive(Debug, Error)]
pub enum Sim2RealError {
    /// A simulation parameter is unknown, mis-specified or out of its valid range.
    #[error("simulation parameter '{name}': {reason}")]
    Param {
        /// Parameter name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// Inconsistent settings or shapes.
    #[error("{0}")]
    Config(String),
    /// A reality's observations do not match the scene or the discrepancy's names.
    #[error("reality '{reality}': {reason}")]
    Reality {
        /// Which reality.
        reality: String,
        /// What does not match.
        reason: String,
    },
    /// Too many samples blew up the simulation to update the distribution.
    #[error(
        "{discarded} of {total} parameter samples gave non-finite rollouts; nothing to update from"
    )]
    Diverged {
        /// Samples discarded.
        discarded: usize,
        /// Samples drawn.
        total: usize,
    },
    /// From the simulator.
    #[error("simulator")]
    Sim(#[from] closedloop_sim::SimError),
    /// From an environment.
    #[error("environment")]
    Env(#[from] closedloop_core::CoreError),
    /// From reinforcement learning.
    #[error("reinforcement learning")]
    Rl(#[from] closedloop_rl::RlError),
    /// From the dataset layer.
    #[error("dataset")]
    Data(#[from] closedloop_data::DataError),
    /// From the networks.
    #[error("network")]
    Nets(#[from] closedloop_nets::NetsError),
}
