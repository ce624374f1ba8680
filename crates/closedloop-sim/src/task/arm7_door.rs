//! `arm7_door_v1`: door opening from camera images (thesis Sec. 2.5, Fig. 2.3 left).
//!
//! Instance (reset): the door frame moved by x ∈ ±8 cm, y ∈ ±4 cm (16 × 8 cm) and turned by
//! a yaw in ±30° (the thesis' handle-pose randomisation), the arm at home with ±0.05 rad
//! noise, gripper open. Cost, as the thesis describes it: the handle "IMU" reading against
//! the demonstrated opened reading — l(z) with α = 1, β = 0.1 on z = imu − imu_open (the two
//! sensors' x axes, so ‖z‖ = 2 sin(Δθ/2) for a door Δθ short of open), weighted 10·(t/T)²
//! so the opening is asked for late — plus small joint-velocity (1e-3) and torque (1e-3)
//! costs. No reach term: the local controllers start from demonstrations. Success: the
//! door opened by at least [`DOOR_SUCCESS_RAD`] at the end. 100 steps of 0.05 s.
//!
//! Scripted demonstrator (full state, privileged): reach 10 cm in front of the handle with
//! the gripper square to the panel, move onto the bar, close, then pull the bar around the
//! hinge (a target 0.35 rad further along the arc) until the door is at −0.95 rad.

use super::arm7::{Arm7, goal_cost, pose_labels, robot_state_names, site_points, yaw_quat};
use super::{Data, Task};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Hinge angle (rad, negative = open) at or below which the door counts as opened.
pub const DOOR_SUCCESS_RAD: f64 = -0.6;
/// Nominal frame position.
const FRAME: [f64; 2] = [0.58, 0.0];
/// Half-ranges of the instance randomisation: x, y (m), yaw (rad).
const HALF_RANGE: [f64; 3] = [0.08, 0.04, 30.0 * std::f64::consts::PI / 180.0];
const HORIZON: usize = 100;

/// The visuomotor door-opening task.
#[derive(Debug, Clone)]
pub struct Arm7DoorTask {
    arm: Arm7,
    frame_mocap: usize,
    hinge_qpos: usize,
    door_body: usize,
    handle: usize,
    approach: usize,
}

impl Arm7DoorTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let site = |n: &str| lookup(model, ObjKind::Site, n);
        Ok(Self {
            arm: Arm7::new(model)?,
            frame_mocap: lookup_mocap(model, "door_frame")?.1,
            hinge_qpos: model.jnt_qposadr()[lookup(model, ObjKind::Joint, "hinge")?] as usize,
            door_body: lookup(model, ObjKind::Body, "door")?,
            handle: site("handle")?,
            approach: site("handle_approach")?,
        })
    }

    /// Places the door frame at offset (dx, dy) and yaw.
    pub fn place(&self, data: &mut Data, dx: f64, dy: f64, yaw: f64) {
        data.mocap_pos_mut()[self.frame_mocap] = [FRAME[0] + dx, FRAME[1] + dy, 0.0];
        data.mocap_quat_mut()[self.frame_mocap] = yaw_quat(yaw);
    }
}

impl Task for Arm7DoorTask {
    fn name(&self) -> &str {
        "arm7_door_v1"
    }
    fn frame_skip(&self) -> usize {
        10
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn observation_names(&self) -> Vec<String> {
        let mut n = robot_state_names();
        n.push("qpos:hinge".into());
        n.push("qvel:hinge".into());
        for s in ["imu", "imu_open"] {
            n.extend((0..3).map(|i| format!("sensor:{s}:{i}")));
        }
        n.extend(site_points(&["handle", "handle_top", "handle_side"]));
        n
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        self.arm.home(data, rng, 0.05);
        let r = |rng: &mut Rng, h: f64| rng.random_range(-h..h);
        let (dx, dy, yaw) = (
            r(rng, HALF_RANGE[0]),
            r(rng, HALF_RANGE[1]),
            r(rng, HALF_RANGE[2]),
        );
        self.place(data, dx, dy, yaw);
    }
    fn cost(&self) -> CostSpec {
        goal_cost(
            "imu",
            Component::axes("sensor:imu", "sensor:imu_open", &["0", "1", "2"]),
            HORIZON,
        )
    }
    fn pose_label_names(&self) -> Vec<String> {
        pose_labels(["handle", "handle_top", "handle_side"])
    }
    fn success(&self, data: &Data) -> bool {
        data.qpos()[self.hinge_qpos] <= DOOR_SUCCESS_RAD
    }
    fn scripted_action(&self, data: &Data, t: usize) -> Vec<f64> {
        let m = data.xmat()[self.door_body];
        // The door's x axis is the panel normal pointing away from the robot.
        let normal = [m[0], m[3], m[6]];
        let up = [0.0, 0.0, 1.0];
        let handle = data.site_xpos()[self.handle];
        // Aim 1 cm past the bar so that it sits between the finger pads, near the palm.
        let grasp = [
            handle[0] + 0.01 * normal[0],
            handle[1] + 0.01 * normal[1],
            handle[2],
        ];
        if t < 20 {
            return self
                .arm
                .controls(data, data.site_xpos()[self.approach], normal, up, 1.0);
        }
        if t < 32 {
            return self.arm.controls(data, grasp, normal, up, 1.0);
        }
        if t < 38 {
            return self.arm.controls(data, grasp, normal, up, -1.0);
        }
        // Pull along the arc: the handle turned a further 0.2 rad about the hinge axis.
        let hinge = data.xpos()[self.door_body];
        let angle = data.qpos()[self.hinge_qpos];
        let step: f64 = if angle > -0.95 { -0.35 } else { 0.0 };
        let (c, s) = (step.cos(), step.sin());
        let r = [handle[0] - hinge[0], handle[1] - hinge[1]];
        let target = [
            hinge[0] + c * r[0] - s * r[1],
            hinge[1] + s * r[0] + c * r[1],
            handle[2],
        ];
        let turned = [
            c * normal[0] - s * normal[1],
            s * normal[0] + c * normal[1],
            0.0,
        ];
        self.arm.controls(data, target, turned, up, -1.0)
    }
}
