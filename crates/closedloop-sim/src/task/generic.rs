//! The task for any MJCF that has no task of its own: every named joint's position and
//! velocity is observed, the reward is zero, the episode lasts 1000 control steps at the
//! simulator's timestep, reset is the model's `qpos0`, and the scripted action is zero.

use super::{Data, Task};
use crate::probe::default_observation_names;
use closedloop_core::CostSpec;
use closedloop_core::seed::Rng;
use mujoco_rs::prelude::MjModel;

/// A task that only observes.
#[derive(Debug, Clone)]
pub struct GenericTask {
    name: String,
    observation: Vec<String>,
    nu: usize,
}

impl GenericTask {
    /// Builds the generic task of a model.
    pub fn new(name: &str, model: &MjModel) -> Self {
        Self {
            name: name.to_string(),
            observation: default_observation_names(model),
            nu: model.ffi().nu as usize,
        }
    }
}

impl Task for GenericTask {
    fn name(&self) -> &str {
        &self.name
    }
    fn frame_skip(&self) -> usize {
        1
    }
    fn max_episode_steps(&self) -> usize {
        1000
    }
    fn observation_names(&self) -> Vec<String> {
        self.observation.clone()
    }
    fn reset(&self, _data: &mut Data, _rng: &mut Rng) {}
    fn cost(&self) -> CostSpec {
        CostSpec::default()
    }
    fn success(&self, _data: &Data) -> bool {
        false
    }
    fn scripted_action(&self, _data: &Data, _t: usize) -> Vec<f64> {
        vec![0.0; self.nu]
    }
}
