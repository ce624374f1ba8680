//! `arm7_pickplace_v1`: pick-and-place of a bottle from camera images (thesis Sec. 2.5,
//! Fig. 2.3 right, Sec. 2.5.1).
//!
//! Instance (reset): the bottle standing anywhere in a 30 × 40 cm area of the table
//! (x ∈ 0.38..0.68 m, y ∈ −0.05..0.35 m) with a yaw drawn over 120°; the goal coaster fixed
//! at (0.45, −0.25); the arm at home with ±0.05 rad noise, gripper open. Cost (Sec. 2.5.1):
//! three points on the bottle against the same points at the goal pose — l(z) with α = 1,
//! β = 0.1 on the 9-D difference, weighted 10·(t/T)² — plus joint-velocity (1e-3) and torque
//! (1e-3) costs. The three points lie on the bottle's axis (bottom, middle, top): the bottle
//! is round, so they measure where it stands and whether it stands upright, not its yaw.
//! Success: at the end the bottle's middle is within [`PLACE_SUCCESS_M`] of the goal's
//! (horizontally) and it stands upright (top above bottom by > 0.15 m). 140 steps of 0.05 s.
//!
//! Scripted demonstrator (full state): approach 12 cm behind the bottle along the line from
//! the shoulder, slide the open gripper onto it (aiming 3 cm past its axis, which the
//! tracking lag takes up), close, lift by 12 cm, carry the bottle (steering by its own position) over the goal,
//! lower, open, lift the open gripper away.

use super::arm7::{
    Arm7, goal_cost, heading, pose_labels, robot_state_names, site_points, yaw_quat,
};
use super::{Data, Task};
use crate::SimError;
use crate::probe::{ObjKind, lookup};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Horizontal distance (m) of the bottle from the goal that counts as placed.
pub const PLACE_SUCCESS_M: f64 = 0.05;
/// The area the bottle is placed in: x range, y range (m), yaw half-range (rad).
const AREA: [(f64, f64); 2] = [(0.38, 0.68), (-0.05, 0.35)];
const YAW_HALF: f64 = 60.0 * std::f64::consts::PI / 180.0;
/// Height of the grasp (m): 12.5 cm up the bottle, above its centre of mass (9 cm), so the
/// held bottle hangs like a pendulum instead of toppling about the finger contacts.
const GRASP_Z: f64 = 0.325;
const HORIZON: usize = 140;
const POINTS: [&str; 3] = ["bottom", "mid", "top"];

/// The visuomotor pick-and-place task.
#[derive(Debug, Clone)]
pub struct Arm7PickPlaceTask {
    arm: Arm7,
    bottle_qpos: usize,
    bottle_sites: [usize; 3],
    goal_sites: [usize; 3],
    shoulder: usize,
}

impl Arm7PickPlaceTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let site = |n: String| lookup(model, ObjKind::Site, &n);
        let sites = |prefix: &str| -> Result<[usize; 3], SimError> {
            Ok([
                site(format!("{prefix}_bottom"))?,
                site(format!("{prefix}_mid"))?,
                site(format!("{prefix}_top"))?,
            ])
        };
        lookup(model, ObjKind::Body, "goal")?;
        Ok(Self {
            arm: Arm7::new(model)?,
            bottle_qpos: model.jnt_qposadr()[lookup(model, ObjKind::Joint, "bottle")?] as usize,
            bottle_sites: sites("bottle")?,
            goal_sites: sites("goal")?,
            shoulder: lookup(model, ObjKind::Body, "link1")?,
        })
    }

    /// Stands the bottle at (x, y) on the table with `yaw`.
    pub fn place(&self, data: &mut Data, x: f64, y: f64, yaw: f64) {
        let q = self.bottle_qpos;
        let quat = yaw_quat(yaw);
        let qpos = data.qpos_mut();
        qpos[q..q + 3].copy_from_slice(&[x, y, 0.2]);
        qpos[q + 3..q + 7].copy_from_slice(&quat);
    }
}

impl Task for Arm7PickPlaceTask {
    fn name(&self) -> &str {
        "arm7_pickplace_v1"
    }
    fn frame_skip(&self) -> usize {
        10
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn observation_names(&self) -> Vec<String> {
        let mut n = robot_state_names();
        n.extend(site_points(&POINTS.map(|p| format!("bottle_{p}"))));
        n.extend(site_points(&POINTS.map(|p| format!("goal_{p}"))));
        n
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        self.arm.home(data, rng, 0.05);
        let x = rng.random_range(AREA[0].0..AREA[0].1);
        let y = rng.random_range(AREA[1].0..AREA[1].1);
        let yaw = rng.random_range(-YAW_HALF..YAW_HALF);
        self.place(data, x, y, yaw);
    }
    fn cost(&self) -> CostSpec {
        let z = POINTS
            .iter()
            .flat_map(|p| {
                Component::axes(
                    &format!("site:bottle_{p}"),
                    &format!("site:goal_{p}"),
                    &["x", "y", "z"],
                )
            })
            .collect();
        goal_cost("bottle_to_goal", z, HORIZON)
    }
    fn pose_label_names(&self) -> Vec<String> {
        pose_labels(["bottle_bottom", "bottle_mid", "bottle_top"])
    }
    fn success(&self, data: &Data) -> bool {
        let p = |s: usize| data.site_xpos()[s];
        let (mid, goal) = (p(self.bottle_sites[1]), p(self.goal_sites[1]));
        let horizontal = ((mid[0] - goal[0]).powi(2) + (mid[1] - goal[1]).powi(2)).sqrt();
        let upright = p(self.bottle_sites[2])[2] - p(self.bottle_sites[0])[2] > 0.15;
        horizontal <= PLACE_SUCCESS_M && upright
    }
    fn scripted_action(&self, data: &Data, t: usize) -> Vec<f64> {
        let up = [0.0, 0.0, 1.0];
        let shoulder = data.xpos()[self.shoulder];
        let bottle = data.site_xpos()[self.bottle_sites[1]];
        let goal = data.site_xpos()[self.goal_sites[1]];
        let to_bottle = heading(shoulder, bottle);
        let at = |p: [f64; 3], back: f64, z: f64| {
            [p[0] - back * to_bottle[0], p[1] - back * to_bottle[1], z]
        };
        let carry_z = GRASP_Z + 0.12;
        let to_goal = heading(shoulder, goal);
        // While the bottle is held, steer the ee so that the bottle (not the ee) gets there.
        let ee = data.site_xpos()[self.arm.ee];
        let held = |z: f64| [ee[0] + goal[0] - bottle[0], ee[1] + goal[1] - bottle[1], z];
        let (target, x, grip) = match t {
            0..20 => (at(bottle, 0.12, GRASP_Z), to_bottle, 1.0),
            20..38 => (at(bottle, -0.03, GRASP_Z), to_bottle, 1.0),
            38..45 => (at(bottle, -0.03, GRASP_Z), to_bottle, -1.0),
            45..58 => (at(bottle, -0.03, carry_z), to_bottle, -1.0),
            58..96 => (held(carry_z), to_goal, -1.0),
            // Lower along a ramp, so that a swinging bottle settles before it lands.
            96..112 => {
                let f = (t - 96) as f64 / 12.0;
                let z = carry_z - f.min(1.0) * (carry_z - GRASP_Z - 0.005);
                (held(z), to_goal, -1.0)
            }
            // Open where the hand is, then rise straight up: dragging the released bottle
            // sideways tips it over.
            112..120 => ([ee[0], ee[1], GRASP_Z + 0.005], to_goal, 1.0),
            _ => ([ee[0], ee[1], carry_z], to_goal, 1.0),
        };
        self.arm.controls(data, target, x, up, grip)
    }
}
