//! `gripper_pusher_ref_v1`: the chapter-3 gripper pusher as the author's reference
//! experiment defines it (thesis Sec. 3.6.1, Appendix A.1.3; `cbfinn/gps`
//! `experiments/mjc_gripper_pusher_pilqr`), on the scene rewritten from its model.
//!
//! - State (36 values, the reference's order): the six joint positions (four arm joints, the
//!   block's z and x slides), their velocities, the four end-effector points (prong tips,
//!   block, goal) and their velocities.
//! - Cost, the reference's three terms weighted 4, 1, 1 (its torque term is defined there but
//!   not summed, so there is none here): block − goal with ½·10·w_t‖d‖² + ½·0.1·log(10⁻⁵ +
//!   w_t²‖d‖²), w_t = ((t+1)/T)² (its `RAMP_QUADRATIC` inside `evallogl2term`); the prongs'
//!   midpoint − block with the same log-l2 loss unramped; the gripper's roll angle with ½·10·q².
//!   The goal site sits 2.5 cm off the block's plane in y, as in the reference, so the block
//!   term never reaches zero.
//! - Conditions: the reference's four block / goal offsets. The reset distribution picks one
//!   of them uniformly (the reference defines no other).
//! - Success: block − goal in the x–z plane within 0.1 of the distance it started at.
//!
//! The end-effector velocities are, as in the reference, finite differences of the points
//! over each control step (`fd:` observations, zero at the first state).
//!
//! Deviation: the block and goal are placed through the block's slide joints and a mocap
//! goal instead of edited body positions (the same world positions; the block's slide
//! coordinates then start at the offset instead of 0).

use super::{Data, Task, reference_state_names, state_term};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// The reference's block and goal offsets (x, z) in metres, conditions 0–3.
pub const REF_CONDITIONS: [([f64; 2], [f64; 2]); 4] = [
    ([0.65, -0.9], [1.6, -0.25]),
    ([1.0, 0.45], [0.2, 1.0]),
    ([0.9, 0.9], [1.25, 0.4]),
    ([0.5, 0.9], [-0.4, 0.75]),
];

/// Success: the block ends within this fraction of its initial distance to the goal.
pub const REF_SUCCESS_FRACTION: f64 = 0.1;

const JOINTS: [&str; 6] = [
    "proximal_j_1",
    "distal_j_1",
    "distal_j_2",
    "distal_j_3",
    "obj_slidez",
    "obj_slidex",
];
const POINTS: [&str; 4] = ["tip_l", "tip_r", "obj", "goal"];
const HORIZON: usize = 100;

/// The reference gripper-pusher task.
#[derive(Debug, Clone)]
pub struct GripperPusherRefTask {
    slide_z: usize,
    slide_x: usize,
    goal_mocap: usize,
    start_mocap: usize,
    obj_site: usize,
    goal_site: usize,
    start_site: usize,
}

impl GripperPusherRefTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let qpos = |j: &str| -> Result<usize, SimError> {
            Ok(model.jnt_qposadr()[lookup(model, ObjKind::Joint, j)?] as usize)
        };
        Ok(Self {
            slide_z: qpos("obj_slidez")?,
            slide_x: qpos("obj_slidex")?,
            goal_mocap: lookup_mocap(model, "goal")?.1,
            start_mocap: lookup_mocap(model, "block_start")?.1,
            obj_site: lookup(model, ObjKind::Site, "obj")?,
            goal_site: lookup(model, ObjKind::Site, "goal")?,
            start_site: lookup(model, ObjKind::Site, "block_start")?,
        })
    }

    fn place(&self, data: &mut Data, block: [f64; 2], goal: [f64; 2]) {
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        data.qpos_mut()[self.slide_x] = block[0];
        data.qpos_mut()[self.slide_z] = block[1];
        data.mocap_pos_mut()[self.goal_mocap] = [goal[0], 0.0, goal[1]];
        data.mocap_pos_mut()[self.start_mocap] = [block[0], 0.0, block[1]];
    }
}

/// Block − goal distance in the x–z plane, from site positions.
fn plane_distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

impl Task for GripperPusherRefTask {
    fn name(&self) -> &str {
        "gripper_pusher_ref_v1"
    }
    fn frame_skip(&self) -> usize {
        5
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn fixed_conditions(&self) -> usize {
        REF_CONDITIONS.len()
    }
    fn apply_condition(&self, data: &mut Data, index: usize) {
        let (block, goal) = REF_CONDITIONS[index % REF_CONDITIONS.len()];
        self.place(data, block, goal);
    }
    fn observation_names(&self) -> Vec<String> {
        reference_state_names(&JOINTS, &POINTS)
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        let i = rng.random_range(0..REF_CONDITIONS.len());
        self.apply_condition(data, i);
    }
    fn cost(&self) -> CostSpec {
        let block_goal = || Component::axes("site:obj", "site:goal", &["x", "y", "z"]);
        let ramp = |scale: f64| Schedule::QuadraticRamp {
            scale,
            horizon: HORIZON,
        };
        let touch: Vec<Component> = ["x", "y", "z"]
            .iter()
            .map(|a| {
                Component::midpoint_minus(
                    &format!("site:tip_l:{a}"),
                    &format!("site:tip_r:{a}"),
                    &format!("site:obj:{a}"),
                )
            })
            .collect();
        CostSpec {
            terms: vec![
                CostTerm {
                    name: "block_goal".into(),
                    kind: TermKind::State {
                        loss: LossTerm::new(10.0, 0.0),
                        z: block_goal(),
                    },
                    weight: ramp(4.0),
                },
                CostTerm {
                    name: "block_goal_log".into(),
                    kind: TermKind::ScaledState {
                        loss: LossTerm::log(0.0, 0.1, 1e-5),
                        z: block_goal(),
                        scale: ramp(1.0),
                    },
                    weight: Schedule::Constant(4.0),
                },
                CostTerm {
                    name: "gripper_block".into(),
                    kind: TermKind::State {
                        loss: LossTerm::log(10.0, 0.1, 1e-5),
                        z: touch,
                    },
                    weight: Schedule::Constant(1.0),
                },
                state_term(
                    "roll",
                    1.0,
                    LossTerm::new(10.0, 0.0),
                    vec![Component::minus_const("qpos:distal_j_3", 0.0)],
                ),
            ],
        }
    }
    fn success(&self, data: &Data) -> bool {
        let x = data.site_xpos();
        let start = plane_distance(&x[self.start_site], &x[self.goal_site]);
        plane_distance(&x[self.obj_site], &x[self.goal_site]) <= REF_SUCCESS_FRACTION * start
    }
    fn scripted_action(&self, _data: &Data, _t: usize) -> Vec<f64> {
        // The reference experiment has no scripted controller; hold still.
        vec![0.0; 4]
    }
}

#[cfg(test)]
mod tests {
    use crate::{MujocoEnv, Scene};
    use closedloop_core::{Env, ResolvedCost};

    #[test]
    fn conditions_place_block_and_goal_and_the_cost_binds() {
        let scene = Scene::load("gripper_pusher_ref_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        let spec = env.spec().clone();
        assert_eq!(spec.observation.dim(), 36);
        assert_eq!(spec.action.dim(), 4);
        let cost = ResolvedCost::resolve(env.cost_spec(), &spec.observation.names).expect("cost");
        let state = env.condition_state(0).expect("condition");
        env.set_state(&state).expect("restore");
        let x = env.observe();
        let at = |n: &str| x[spec.observation.names.iter().position(|m| m == n).expect(n)];
        // Block site = slide offsets + 0.025; goal site = mocap + 0.05.
        assert!((at("site:obj:x") - 0.675).abs() < 1e-9);
        assert!((at("site:obj:z") + 0.875).abs() < 1e-9);
        assert!((at("site:goal:x") - 1.65).abs() < 1e-9);
        assert!((at("site:goal:z") + 0.2).abs() < 1e-9);
        let d = cost.distance(&x).expect("headline distance");
        assert!((d - (0.975f64.powi(2) + 0.025f64.powi(2) + 0.675f64.powi(2)).sqrt()).abs() < 1e-9);
        // Free motion under full torque moves the arm, not the block.
        for _ in 0..20 {
            env.step(&[2.0, 0.0, 0.0, 0.0]).expect("step");
        }
        let y = env.observe();
        assert!((y[0] - x[0]).abs() > 0.1, "shoulder moved");
        // The tips' fd velocities are their last step's displacement over 0.05 s.
        let i = spec
            .observation
            .names
            .iter()
            .position(|n| n == "fd:site:tip_l:x")
            .expect("fd");
        let before = env.observe()[24];
        assert_eq!(i, 24);
        assert!(before != 0.0);
        let p0 = env.observe()[12];
        env.step(&[0.0; 4]).expect("step");
        let z = env.observe();
        assert!((z[24] - (z[12] - p0) / 0.05).abs() < 1e-9);
        env.set_state(&state).expect("restore");
        assert!(env.observe()[24..36].iter().all(|v| *v == 0.0));
        assert!((y[4] - x[4]).abs() < 1e-9 && (y[5] - x[5]).abs() < 1e-9);
    }
}
