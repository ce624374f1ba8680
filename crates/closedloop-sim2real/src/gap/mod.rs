//! Sim-to-real gap diagnosis (issue 6): where a nominal simulation departs from recorded
//! "real" rollouts, which unmodelled effect explains it, and how far it shrinks once that
//! effect is added.
//!
//! - the input contract, a LeRobot dataset checked against any MJCF scene, is
//!   [`crate::recorded`] (shared with SimOpt's dataset reality).
//! - [`shoot`]: multiple-shooting prediction of an episode under a hypothesis (model
//!   overrides plus command delay/deadzone and sensor bias/delay), with [`reading`] for
//!   what a biased or delayed sensor reported at an anchor.
//! - [`score`]: noise levels estimated from the data, noise-normalised residuals, each
//!   dimension's share of them.
//! - [`effects`]: the 11-effect library, its candidates per element (and `all`) with
//!   search spaces scaled by [`scales`]; [`hypothesis`]: hypotheses → overrides + runtime
//!   effects.
//! - [`evaluate`]: parallel scoring of hypotheses, the bootstrap noise floor and the
//!   model-based noise refinement; [`fit`]: grid screening, CEM, golden-section polish.
//! - [`noise_model`]: measurement and process noise from the lag profile of a model's
//!   errors within what the data allow ([`noise_bounds`]), with [`quantise`] for
//!   readings on an encoder's grid; [`bootstrap`]: the
//!   verdict's parametric-bootstrap test with re-fitting ([`tails`]: its p-values);
//!   [`identify`]: ties between effects and the excitation that would separate them;
//!   [`velocity`]: velocities of position-only joints for the force localisation.
//! - [`contract`]: the split, the burn-in and what the data must hold; [`singles`]: every
//!   candidate fitted alone and ranked on the held-out episodes.
//! - [`select`]: the shooting horizon and greedy forward selection; [`locate`]: shares per
//!   dimension and phase, onset; [`forces`]: the joints where the missing generalised
//!   force acts; [`diagnose`]: the pipeline; [`report`]: its result types.
//!
//! It does not write files or plots (the CLI's `gap` command does) nor simulate runtime
//! effects in training envs (`corrected.json` names them).

pub mod bootstrap;
pub mod contract;
pub mod diagnose;
pub mod effects;
pub mod evaluate;
pub mod fit;
pub mod forces;
pub mod hypothesis;
pub mod identify;
pub mod locate;
pub mod noise_bounds;
pub mod noise_model;
pub mod quantise;
pub mod reading;
pub mod report;
pub mod scales;
pub mod score;
pub mod select;
pub mod shoot;
pub mod singles;
pub mod tails;
pub mod velocity;
pub mod verdict;

pub use crate::recorded::{RealData, RealEpisode, frame_skip};
pub use diagnose::{DiagnoseConfig, diagnose};
pub use effects::{Candidate, Effect};
pub use report::{ChosenEffect, Corrected, Diagnosis};
pub use shoot::{Commands, Prediction, Runtime, ShootConfig, predict};

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_diagnose;
