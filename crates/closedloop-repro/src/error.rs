//! Errors of a reproduction run.

/// A failed reproduction.
#[derive(Debug, thiserror::Error)]
pub enum ReproError {
    /// The simulator failed to load or step.
    #[error(transparent)]
    Sim(#[from] closedloop_sim::SimError),
    /// A trajectory-optimisation step failed.
    #[error(transparent)]
    Traj(#[from] closedloop_traj::TrajError),
    /// A policy-gradient learner failed.
    #[error(transparent)]
    Rl(#[from] closedloop_rl::RlError),
    /// SimOpt failed.
    #[error(transparent)]
    Sim2Real(#[from] closedloop_sim2real::Sim2RealError),
    /// The visuomotor pipeline failed.
    #[error(transparent)]
    Visuomotor(#[from] closedloop_visuomotor::VisuomotorError),
    /// The TCN pipeline failed.
    #[error(transparent)]
    Tcn(#[from] closedloop_tcn::TcnError),
    /// Writing the report failed.
    #[error(transparent)]
    Data(#[from] closedloop_data::DataError),
    /// Drawing a plot failed.
    #[error("plot: {0}")]
    Plot(String),
    /// A bad request.
    #[error("{0}")]
    Usage(String),
    /// JSON encoding failed.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}
