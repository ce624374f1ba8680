//! The simulated hand of `hand3_tactile_v1` (Sec. 4.5.1, Fig. 4.3) and the regrasp world
//! on it: [`config`] the trial protocol and objects, [`electrodes`] the BioTac-like
//! spread of pad forces, [`sim`] the MuJoCo grasp trials, [`collect`] many of them in parallel, [`world`] the
//! [`crate::GraspWorld`] of the simulated hand with a stability predictor.

pub mod collect;
pub mod config;
pub mod electrodes;
pub mod sim;
pub mod world;

pub use collect::{CollectSpec, collect, trial, trial_seed};
pub use config::{GraspObject, MountPose, TrialConfig};
pub use electrodes::ElectrodeSpread;
pub use sim::{FINGERS, GraspRecord, HandSim, SCENE, STATE_DIMS, STATE_NAMES};
pub use world::{HandWorld, WorldStats};
