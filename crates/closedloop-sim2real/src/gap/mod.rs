//! Sim-to-real gap diagnosis (issue 6): where a nominal simulation departs from recorded
//! "real" rollouts, which unmodelled effect explains it, and how far it shrinks once that
//! effect is added.
//!
//! - the input contract, a LeRobot dataset checked against any MJCF scene, is
//!   [`crate::recorded`] (shared with SimOpt's dataset reality).
//! - [`shoot`]: multiple-shooting prediction of an episode under a hypothesis (model
//!   overrides plus command delay/deadzone and sensor bias/delay).
//! - [`score`]: noise levels estimated from the data, noise-normalised residuals, the
//!   discrepancy and each dimension's share of it.

pub mod score;
pub mod shoot;

pub use crate::recorded::{RealData, RealEpisode, frame_skip};
pub use shoot::{Runtime, ShootConfig, predict};

#[cfg(test)]
mod tests;
