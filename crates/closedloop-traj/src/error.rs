//! Errors of the trajectory optimisers. Numerical trouble that the algorithms can recover
//! from (a non-PD Q_uu, a degenerate temperature) is handled inside them; what reaches the
//! caller is bad input or a simulator failure.

/// An error of a trajectory-optimisation step.
#[derive(Debug, thiserror::Error)]
pub enum TrajError {
    /// Array shapes do not agree.
    #[error("shape mismatch: {0}")]
    Shape(String),
    /// Too few samples for the requested update.
    #[error("need at least {need} samples per condition, got {got}")]
    TooFewSamples {
        /// Minimum.
        need: usize,
        /// Given.
        got: usize,
    },
    /// A sample's cost or state was NaN or infinite.
    #[error("non-finite {what} in sample {sample} at step {step}")]
    NonFinite {
        /// Which array.
        what: &'static str,
        /// Sample index.
        sample: usize,
        /// Time step.
        step: usize,
    },
    /// The environment failed while sampling.
    #[error("environment")]
    Env(#[from] closedloop_core::CoreError),
    /// A bad configuration value.
    #[error("invalid config: {0}")]
    Config(String),
}
