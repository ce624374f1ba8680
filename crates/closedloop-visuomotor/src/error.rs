//! Errors of the visuomotor pipeline.

/// A visuomotor-pipeline error.
#[derive(Debug, thiserror::Error)]
pub enum VisuomotorError {
    /// A setting that cannot work.
    #[error("config: {0}")]
    Config(String),
    /// A dataset or checkpoint that does not fit the scene or the network.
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
    /// Trajectory-optimisation failure.
    #[error(transparent)]
    Traj(#[from] closedloop_traj::TrajError),
    /// JSON (run state).
    #[error("run state: {0}")]
    Json(#[from] serde_json::Error),
}
