//! Errors of the network crate: bad input shapes, inconsistent configs, checkpoints that do
//! not match a model, non-finite values.

use thiserror::Error;

/// What can go wrong building, running or loading a network.
#[derive(Debug, Error)]
pub enum NetsError {
    /// An input tensor of the wrong shape (e.g. an image of the wrong size or channel count).
    #[error("{what}: expected shape {expected}, got {got:?}")]
    Shape {
        /// Which input.
        what: String,
        /// The expected shape, in words (e.g. `[batch, 3, 64, 80]`).
        expected: String,
        /// The shape received.
        got: Vec<usize>,
    },
    /// A config that cannot build a network (e.g. an image too small for the conv stages).
    #[error("invalid config: {0}")]
    Config(String),
    /// Checkpoint tensors that do not fit the model: every missing, unexpected and mis-shaped
    /// tensor is listed.
    #[error("checkpoint does not match the model: {0}")]
    Checkpoint(String),
    /// A tensor that could not be read back from its device.
    #[error("reading a tensor back from the device failed: {0}")]
    Read(String),
    /// NaN or infinity where finite values are required.
    #[error("non-finite values in {0}")]
    NonFinite(String),
    /// A backend that is not compiled in or cannot start.
    #[error("backend '{0}' is not available: {1}")]
    Backend(String, String),
}
