//! Errors of the imitation crate.

use thiserror::Error;

/// What can go wrong in imitation learning.
#[derive(Debug, Error)]
pub enum ImitationError {
    /// A specification or setting that cannot be used (with the reason).
    #[error("{0}")]
    Config(String),
    /// Inputs whose dimensions do not match.
    #[error("dimension mismatch: {0}")]
    Mismatch(String),
    /// A loss that became NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which quantity.
        what: String,
    },
    /// A dataset or checkpoint that cannot be read or written (with the reason).
    #[error("{0}")]
    Data(String),
    /// From the policy optimiser.
    #[error(transparent)]
    Rl(#[from] closedloop_rl::RlError),
    /// From the networks.
    #[error(transparent)]
    Nets(#[from] closedloop_nets::NetsError),
}
