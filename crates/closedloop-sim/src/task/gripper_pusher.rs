//! `gripper_pusher_v1`: a 4-DoF arm with a gripper pushes a block onto a goal (thesis
//! Sec. 3.6.1, Appendix A.1.3). Cost, as in the thesis: three l(z) terms (Eq. A.1) weighted
//! 4, 1, 1 — block − goal (α = 10, β = 0.1), gripper − block (α = 10, β = 0.1), and the fourth
//! joint's angle (α = 10, β = 0), which keeps the gripper in the block's plane — plus a small
//! torque penalty. Reset: block uniform in x ∈ [0.45, 0.60] m, y ∈ [−0.15, 0.15] m; goal at
//! least 0.12 m from it in x ∈ [0.40, 0.70] m, y ∈ [−0.25, 0.25] m; arm near its zero pose.
//! 100 steps of 0.05 s.

use super::reach::JtReach;
use super::{Data, Task, action_term, dist, norm, state_term};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, LossTerm};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// The gripper-pusher task.
#[derive(Debug, Clone)]
pub struct GripperPusherTask {
    grip: usize,
    block: usize,
    block_qpos: usize,
    goal_body: usize,
    goal_mocap: usize,
    j4_qpos: usize,
    terms: [(f64, LossTerm); 3],
    block_z: f64,
    reach: JtReach,
}

impl GripperPusherTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let joint = |n: &str| lookup(model, ObjKind::Joint, n);
        let gear =
            |a: &str| lookup(model, ObjKind::Actuator, a).map(|i| model.actuator_gear()[i][0]);
        let (goal_body, goal_mocap) = lookup_mocap(model, "goal")?;
        let grip = lookup(model, ObjKind::Site, "grip")?;
        let dofs = vec![
            (model.jnt_dofadr()[joint("j1")?] as usize, gear("j1")?),
            (model.jnt_dofadr()[joint("j2")?] as usize, gear("j2")?),
            (model.jnt_dofadr()[joint("j3")?] as usize, gear("j3")?),
        ];
        Ok(Self {
            grip,
            block: lookup(model, ObjKind::Body, "block")?,
            block_z: model.body_pos()[lookup(model, ObjKind::Body, "block")?][2],
            block_qpos: model.jnt_qposadr()[joint("block_x")?] as usize,
            goal_body,
            goal_mocap,
            j4_qpos: model.jnt_qposadr()[joint("j4")?] as usize,
            terms: [
                (4.0, LossTerm::new(10.0, 0.1)),
                (1.0, LossTerm::new(10.0, 0.1)),
                (1.0, LossTerm::new(10.0, 0.0)),
            ],
            reach: JtReach {
                site: grip,
                dofs,
                kp: 60.0,
                kd: 8.0,
                kq: 0.3,
                axes: [true, true, false],
            },
        })
    }

    /// The pre-push point 9 cm behind the block on the goal–block line.
    pub fn pre_push_point(&self, data: &Data) -> [f64; 2] {
        let (b, u) = self.push_direction(data);
        [b[0] - 0.09 * u[0], b[1] - 0.09 * u[1]]
    }

    fn push_direction(&self, data: &Data) -> ([f64; 2], [f64; 2]) {
        let b = data.xpos()[self.block];
        let g = data.xpos()[self.goal_body];
        let d = [g[0] - b[0], g[1] - b[1]];
        let n = norm(&d).max(1e-6);
        ([b[0], b[1]], [d[0] / n, d[1] / n])
    }

    /// The next waypoint towards the pre-push point: along a 12 cm circle round the block
    /// while the gripper is more than 0.35 rad away from the pre-push bearing.
    fn pre_push_target(&self, data: &Data) -> [f64; 2] {
        use std::f64::consts::PI;
        let (b, u) = self.push_direction(data);
        let x = data.site_xpos()[self.grip];
        let bearing = (x[1] - b[1]).atan2(x[0] - b[0]);
        let wanted = (-u[1]).atan2(-u[0]);
        let diff = (wanted - bearing + PI).rem_euclid(2.0 * PI) - PI;
        if diff.abs() > 0.35 {
            let a = bearing + diff.clamp(-0.6, 0.6);
            [b[0] + 0.12 * a.cos(), b[1] + 0.12 * a.sin()]
        } else {
            self.pre_push_point(data)
        }
    }

    fn block_goal(&self, data: &Data) -> Vec<f64> {
        dist(
            &data.xpos()[self.block][..2],
            &data.xpos()[self.goal_body][..2],
        )
    }
}

/// The four training conditions, (block x, y) and (goal x, y) in metres — our
/// reconstruction of Fig. A.1 (the figure is a picture; these follow its description).
/// Conditions 0 and 2 are the hard ones: the block starts far from both the gripper (at
/// (0.69, 0) in the zero pose) and the goal, so the arm must travel round it to push.
pub const THESIS_CONDITIONS: [([f64; 2], [f64; 2]); 4] = [
    ([0.45, 0.25], [0.66, -0.20]),
    ([0.58, 0.10], [0.58, -0.08]),
    ([0.42, -0.25], [0.66, 0.18]),
    ([0.60, -0.10], [0.60, 0.08]),
];

impl Task for GripperPusherTask {
    fn fixed_conditions(&self) -> usize {
        THESIS_CONDITIONS.len()
    }
    fn apply_condition(&self, data: &mut Data, index: usize) {
        let (block, goal) = THESIS_CONDITIONS[index % THESIS_CONDITIONS.len()];
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        let q = self.block_qpos;
        data.qpos_mut()[q] = block[0] - 0.55;
        data.qpos_mut()[q + 1] = block[1] - 0.10;
        data.mocap_pos_mut()[self.goal_mocap] = [goal[0], goal[1], 0.001];
    }
    fn name(&self) -> &str {
        "gripper_pusher_v1"
    }
    fn frame_skip(&self) -> usize {
        10
    }
    fn max_episode_steps(&self) -> usize {
        100
    }
    fn observation_names(&self) -> Vec<String> {
        let mut n: Vec<String> = ["j1", "j2", "j3", "j4", "finger_l"]
            .iter()
            .map(|j| format!("qpos:{j}"))
            .collect();
        n.extend(
            ["j1", "j2", "j3", "j4", "finger_l"]
                .iter()
                .map(|j| format!("qvel:{j}")),
        );
        n.extend(
            [
                "site:grip:x",
                "site:grip:y",
                "site:grip:z",
                "body:block:x",
                "body:block:y",
                "qpos:block_yaw",
                "qvel:block_x",
                "qvel:block_y",
                "qvel:block_yaw",
                "body:goal:x",
                "body:goal:y",
            ]
            .map(String::from),
        );
        n
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        for q in data.qpos_mut()[..3].iter_mut() {
            *q = rng.random_range(-0.05..0.05);
        }
        let block = [rng.random_range(0.45..0.60), rng.random_range(-0.15..0.15)];
        let goal = loop {
            let g = [rng.random_range(0.40..0.70), rng.random_range(-0.25..0.25)];
            if norm(&dist(&g, &block)) > 0.12 {
                break g;
            }
        };
        // Block joints are slides relative to the body's rest position (0.55, 0.1).
        let q = self.block_qpos;
        data.qpos_mut()[q] = block[0] - 0.55;
        data.qpos_mut()[q + 1] = block[1] - 0.10;
        data.qpos_mut()[q + 2] = rng.random_range(-0.3..0.3);
        data.qvel_mut().fill(0.0);
        data.mocap_pos_mut()[self.goal_mocap] = [goal[0], goal[1], 0.001];
    }
    fn cost(&self) -> CostSpec {
        let [(w0, l0), (w1, l1), (w2, l2)] = self.terms;
        // The block only slides in x, y and turns about z: its height stays at its rest z.
        let mut gripper_block = Component::axes("site:grip", "body:block", &["x", "y"]);
        gripper_block.push(Component::minus_const("site:grip:z", self.block_z));
        CostSpec {
            terms: vec![
                state_term(
                    "block_goal",
                    w0,
                    l0,
                    Component::axes("body:block", "body:goal", &["x", "y"]),
                ),
                state_term("gripper_block", w1, l1, gripper_block),
                state_term(
                    "joint4",
                    w2,
                    l2,
                    vec![Component::minus_const("qpos:j4", 0.0)],
                ),
                action_term("torque", 1e-3),
            ],
        }
    }
    fn success(&self, data: &Data) -> bool {
        norm(&self.block_goal(data)) < 0.05
    }
    fn scripted_action(&self, data: &Data, _t: usize) -> Vec<f64> {
        // Approach only: bring the gripper to the pre-push pose 9 cm behind the block (seen
        // from the goal), circling the block at 12 cm so as not to knock it. The push itself
        // is what trajectory optimisation learns (thesis Sec. 3.6.1); a stateless scripted
        // push was not reliable enough to call a demonstration.
        let target = self.pre_push_target(data);
        let mut a = self.reach.controls(data, &[target[0], target[1], 0.0]);
        let j4 = data.qpos()[self.j4_qpos];
        a.push((-2.0 * j4 - 0.2 * data.qvel()[self.j4_qpos]).clamp(-1.0, 1.0));
        a.push(0.0); // gripper closed: a flat pushing face
        a
    }
}
