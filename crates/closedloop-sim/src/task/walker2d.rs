//! `walker2d_v1`: the planar biped of thesis Sec. 6.6 (Fig. 6.1 left), as Gym's Walker2d
//! sets it up. Observation: the torso's height offset and pitch and the six leg joints'
//! angles (`qpos`, without the forward position, so the walker is the same anywhere on
//! the floor), then all nine velocities — 17 values. Reset: the standing pose with every
//! coordinate and velocity perturbed uniformly by ±5·10⁻³. Control: 4 simulator steps per
//! action (125 Hz → 0.008 s), 1000 steps (8 s). The episode ends when the torso's centre
//! leaves 0.8–2.0 m height or it pitches more than 1 rad (it fell).
//!
//! Its cost is only the torque penalty 10⁻³‖u‖²: running forward, running backward and
//! jumping are rewards on velocities and heights that the cost layer's l(z) terms cannot
//! express; `closedloop-imitation`'s walker task computes them (it reads the torso's
//! position here, [`WALKER_TORSO_REST_M`] above the root). No scripted controller (zero
//! action).

use super::{Data, Task, action_term};
use crate::SimError;
use crate::probe::{ObjKind, lookup};
use closedloop_core::CostSpec;
use closedloop_core::seed::Rng;
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Height (m) of the torso's centre at the root's zero (the standing pose).
pub const WALKER_TORSO_REST_M: f64 = 1.25;
/// The healthy band of the torso centre's height (m).
pub const WALKER_HEALTHY_HEIGHT_M: [f64; 2] = [0.8, 2.0];
/// The largest healthy torso pitch (rad).
pub const WALKER_HEALTHY_PITCH_RAD: f64 = 1.0;

/// The joints of `walker2d_v1`, root first.
pub const WALKER_JOINTS: [&str; 9] = [
    "rootx",
    "rootz",
    "rooty",
    "hip_right",
    "knee_right",
    "ankle_right",
    "hip_left",
    "knee_left",
    "ankle_left",
];

/// The walker task.
#[derive(Debug, Clone)]
pub struct Walker2dTask {
    nu: usize,
}

impl Walker2dTask {
    /// Checks the scene has the walker's joints in order.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        for (i, name) in WALKER_JOINTS.iter().enumerate() {
            let j = lookup(model, ObjKind::Joint, name)?;
            if model.jnt_qposadr()[j] as usize != i {
                return Err(SimError::InvalidValue {
                    target: format!("joint {name}"),
                    reason: format!("walker2d expects it at qpos[{i}]"),
                });
            }
        }
        Ok(Self {
            nu: model.ffi().nu as usize,
        })
    }
}

/// The torso centre's height (m) and pitch (rad) in `data`.
pub fn walker_torso(data: &Data) -> (f64, f64) {
    let q = data.qpos();
    (WALKER_TORSO_REST_M + q[1], q[2])
}

impl Task for Walker2dTask {
    fn name(&self) -> &str {
        "walker2d_v1"
    }
    fn frame_skip(&self) -> usize {
        4
    }
    fn max_episode_steps(&self) -> usize {
        1000
    }
    fn observation_names(&self) -> Vec<String> {
        let pos = WALKER_JOINTS[1..].iter().map(|j| format!("qpos:{j}"));
        let vel = WALKER_JOINTS.iter().map(|j| format!("qvel:{j}"));
        pos.chain(vel).collect()
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        // The scene's qpos0 is the standing pose (all zeros).
        for q in data.qpos_mut() {
            *q = rng.random_range(-5e-3..5e-3);
        }
        for v in data.qvel_mut() {
            *v = rng.random_range(-5e-3..5e-3);
        }
    }
    fn cost(&self) -> CostSpec {
        CostSpec {
            terms: vec![action_term("torque", 1e-3)],
        }
    }
    fn success(&self, _data: &Data) -> bool {
        false
    }
    fn terminated(&self, data: &Data) -> bool {
        let (h, pitch) = walker_torso(data);
        let [lo, hi] = WALKER_HEALTHY_HEIGHT_M;
        !(h > lo && h < hi && pitch.abs() < WALKER_HEALTHY_PITCH_RAD)
    }
    fn scripted_action(&self, _data: &Data, _t: usize) -> Vec<f64> {
        vec![0.0; self.nu]
    }
}
