//! Errors of the TCN pipeline.

/// A TCN-pipeline error.
#[derive(Debug, thiserror::Error)]
pub enum TcnError {
    /// A setting that cannot work.
    #[error("config: {0}")]
    Config(String),
    /// Data that do not fit together or do not hold what an evaluation needs.
    #[error("{0}")]
    Mismatch(String),
    /// Simulator or rendering failure.
    #[error(transparent)]
    Sim(#[from] closedloop_sim::SimError),
    /// Environment contract failure.
    #[error(transparent)]
    Env(#[from] closedloop_core::CoreError),
    /// Dataset / checkpoint I/O.
    #[error(transparent)]
    Data(#[from] closedloop_data::DataError),
    /// Network failure.
    #[error(transparent)]
    Nets(#[from] closedloop_nets::NetsError),
    /// JSON side files.
    #[error("json: {0}")]
    Json(#[from] serde_json::Error),
    /// An image that does not decode.
    #[error("image: {0}")]
    Image(String),
    /// A non-finite training loss.
    #[error("non-finite {what} at step {step}")]
    NonFinite {
        /// Which quantity.
        what: String,
        /// Training step.
        step: usize,
    },
}
