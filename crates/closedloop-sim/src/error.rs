//! Errors of the simulation layer. Every message names the file, object or value at fault.

use std::path::PathBuf;

/// An error from loading, configuring, stepping or rendering a scene.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The scene file does not exist.
    #[error("scene not found: {path} (known scenes: {known})")]
    SceneNotFound {
        /// Where it was looked for.
        path: PathBuf,
        /// Names of the scenes in the scenes folder.
        known: String,
    },
    /// MuJoCo's compiler rejected the file.
    #[error("MuJoCo could not load {path}: {message}")]
    Compile {
        /// The MJCF file.
        path: PathBuf,
        /// MuJoCo's compiler message.
        message: String,
    },
    /// A name that the model does not have.
    #[error("unknown {kind} '{name}' in model '{model}' (available: {available})")]
    UnknownName {
        /// Object kind: joint, actuator, camera, ...
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The model's name.
        model: String,
        /// Names the model does have.
        available: String,
    },
    /// A malformed probe or override specification.
    #[error("bad {what} '{spec}': {reason}")]
    BadSpec {
        /// What was being parsed.
        what: &'static str,
        /// The offending text.
        spec: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A parameter value outside what MuJoCo accepts.
    #[error("invalid value for {target}: {reason}")]
    InvalidValue {
        /// The parameter.
        target: String,
        /// Why.
        reason: String,
    },
    /// Requested image size exceeds the scene's offscreen buffer.
    #[error(
        "image size {width}x{height} exceeds the offscreen buffer {max_width}x{max_height} of {model}; \
         raise <visual><global offwidth=.. offheight=..> in the MJCF"
    )]
    ImageTooLarge {
        /// Requested width.
        width: usize,
        /// Requested height.
        height: usize,
        /// offwidth.
        max_width: usize,
        /// offheight.
        max_height: usize,
        /// Model name.
        model: String,
    },
    /// The renderer (EGL / OpenGL) failed.
    #[error("rendering failed: {0}")]
    Render(String),
    /// The physics became non-finite.
    #[error(
        "simulation diverged at t = {time_s} s (non-finite or exploding state); check the controls and the model"
    )]
    Diverged {
        /// Simulation time of the failure.
        time_s: f64,
    },
    /// An environment contract error.
    #[error(transparent)]
    Env(#[from] closedloop_core::CoreError),
}

impl From<SimError> for closedloop_core::CoreError {
    fn from(e: SimError) -> Self {
        match e {
            SimError::Env(inner) => inner,
            SimError::Diverged { time_s } => closedloop_core::CoreError::Diverged { time_s },
            other => closedloop_core::CoreError::Simulator(other.to_string()),
        }
    }
}
