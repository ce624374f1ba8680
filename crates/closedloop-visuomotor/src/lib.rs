//! Visuomotor PI-GPS (thesis chapter 2, Sec. 2.4–2.5): learning door opening and
//! pick-and-place policies that map camera images and robot state to torques.
//!
//! - [`demos`]: scripted full-state demonstrations as LeRobot datasets, and the TVLG
//!   controllers they initialise;
//! - [`pose_data`]: pose-labelled camera images (random object poses and practice
//!   rollouts) for pre-training the trunk;
//! - [`trunk`]: the pose-pre-trained conv trunk, frozen, as a frame → feature-points map;
//! - [`visual_env`]: a task env whose observation carries those points (current and first
//!   frame), rendered through EGL on every step;
//! - [`policy`]: the visuomotor net's head as the `GlobalPolicy` of MDGPS / global policy
//!   sampling, seeing only robot state and feature points;
//! - [`schedule`]: the gripper, which follows the demonstrations' time schedule instead of
//!   the policy (the thesis' policy commands the seven arm torques only);
//! - [`run`] (configured by [`config`]): demonstrations → local sampling → global policy
//!   sampling, resumable, with test-instance evaluation and timing.
//!
//! Not here: the pose pre-training loop (`closedloop-rl::supervised`), the trajectory
//! optimisers and Algorithm 1 (`closedloop-traj`), the scenes and tasks (`closedloop-sim`).

pub mod config;
pub mod demos;
mod error;
pub mod placement;
pub mod policy;
mod policy_store;
pub mod pose_data;
pub mod run;
pub mod scaling;
pub mod schedule;
pub mod trunk;
pub mod visual_env;

pub use config::{AfterInit, GpsVisionConfig};
pub use error::VisuomotorError;
pub use policy::{HeadTrainConfig, PolicyInputs, VisionPolicy};
pub use run::{GpsVisionRun, IterationRecord};
pub use schedule::ActionSchedule;
pub use trunk::FrozenTrunk;
pub use visual_env::{Timers, Timing, VisualEnv};

#[cfg(test)]
mod demos_tests;
#[cfg(test)]
mod policy_tests;
#[cfg(test)]
mod run_tests;
#[cfg(test)]
mod schedule_tests;
#[cfg(test)]
mod visual_env_tests;
