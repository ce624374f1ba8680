//! Errors of the RL engines.

use thiserror::Error;

/// What can go wrong in training.
#[derive(Debug, Error)]
pub enum RlError {
    /// The environment failed.
    #[error("environment")]
    Env(#[from] closedloop_core::CoreError),
    /// A network operation failed.
    #[error("network")]
    Nets(#[from] closedloop_nets::NetsError),
    /// Bad settings or inputs.
    #[error("invalid setting: {0}")]
    Config(String),
    /// A non-finite loss, gradient or parameter; training stops at the last good state.
    #[error("non-finite {what} at iteration {iteration}; the last good policy is kept")]
    NonFinite {
        /// What became non-finite.
        what: String,
        /// The iteration at which it happened.
        iteration: usize,
    },
}
