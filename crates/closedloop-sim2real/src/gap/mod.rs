//! Sim-to-real gap diagnosis (issue 6): where a nominal simulation departs from recorded
//! "real" rollouts, which unmodelled effect explains it, and how far it shrinks once that
//! effect is added.
//!
//! - [`data`]: the input contract — a LeRobot dataset checked against any MJCF scene.

pub mod data;

pub use data::{RealData, RealEpisode, frame_skip};

#[cfg(test)]
mod tests;
