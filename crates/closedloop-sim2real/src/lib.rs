//! `closedloop-sim2real`: SimOpt (thesis chapter 7, Alg. 3) — learning the distribution of
//! simulation parameters from rollouts of a held-out "reality".
//!
//! - [`params`]: named scalar parameters ξ over MJCF quantities (through the foundation's
//!   overrides), with units, valid ranges and linear/log10 scales.
//! - [`distribution`]: the full-covariance Gaussian p_φ(ξ), clipped sampling, jitter repair
//!   and its REPS update under a KL bound (Table A.3).
//! - [`discrepancy`]: D(τ_sim, τ_real) of Eq. 7.4 with Gaussian smoothing and explicit
//!   handling of unequal lengths.
//! - [`reality`]: held-out sources of "real" rollouts — a differently-parameterised scene, or
//!   a LeRobot dataset ([`recorded`]: such a dataset checked against a scene).
//! - [`rollout`]: lock-stepped simulated rollouts of every (ξ, real episode) pair, closed- or
//!   open-loop, in parallel; [`policy`]: batched policies.
//! - [`randomized`]: domain randomisation as an `Env` (ξ redrawn at every reset).
//! - [`simopt`]: the Alg. 3 loop — PPO on p_i, real rollouts, REPS updates of p;
//!   [`record`]: what it records per update and iteration.
//! - [`presets`]: the thesis tasks' parameter spaces and observed dimensions.
//! - [`gap`]: the sim-to-real gap diagnosis (issue 6): which unmodelled effect separates a
//!   scene from recorded data, where, and how far the gap shrinks once it is added.
//!
//! It does not train networks itself (PPO is `closedloop-rl`'s) nor write files (the CLI
//! does, through `closedloop-data`).

pub mod discrepancy;
pub mod distribution;
pub mod error;
pub mod gap;
pub mod params;
pub mod policy;
pub mod presets;
pub mod randomized;
pub mod reality;
pub mod record;
pub mod recorded;
pub mod rollout;
pub mod simopt;

pub use discrepancy::{DiscrepancyConfig, LengthPolicy, discrepancy};
pub use distribution::{ParamDistribution, UpdateInfo};
pub use error::Sim2RealError;
pub use params::{ParamSpace, ParamSpec, Scale};
pub use policy::{BatchPolicy, ConstantPolicy, MeanPolicy};
pub use randomized::{Randomization, RandomizedEnv, Trained, train_randomized};
pub use reality::{DatasetReality, Reality, SceneReality};
pub use record::{Event, IterationRecord, UpdateRecord};
pub use rollout::{Episode, RolloutMode, Start};
pub use simopt::{SimOpt, SimOptConfig, TrainOutcome};

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_dataset;
#[cfg(test)]
mod tests_swing_peg;
