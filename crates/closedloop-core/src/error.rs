//! Errors of the env contract.

/// An error raised by an environment or by the contract checks around it.
#[derive(Debug, thiserror::Error)]
pub enum CoreError {
    /// An action of the wrong length was passed to `step`.
    #[error("action has {got} dimensions, the action space has {expected}")]
    ActionDim {
        /// Dimension the action space declares.
        expected: usize,
        /// Dimension that was passed.
        got: usize,
    },
    /// An action contained NaN or infinity.
    #[error("action dimension {index} ({name}) is not finite: {value}")]
    ActionNotFinite {
        /// Index into the action vector.
        index: usize,
        /// The space's name of that dimension.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// `step` was called before `reset` or after the episode ended.
    #[error("step called on an episode that is {0}; call reset first")]
    NotRunning(&'static str),
    /// A saved state does not fit this environment.
    #[error("state has {got} values, this environment's state has {expected}")]
    StateDim {
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// The underlying simulator failed.
    #[error("simulator: {0}")]
    Simulator(String),
    /// The physics became non-finite or exploded (e.g. under an extreme sampled parameter);
    /// the episode cannot go on, but a fresh reset can.
    #[error(
        "simulator: simulation diverged at t = {time_s} s (non-finite or exploding state); check the controls and the model"
    )]
    Diverged {
        /// Simulation time of the failure (s).
        time_s: f64,
    },
}
