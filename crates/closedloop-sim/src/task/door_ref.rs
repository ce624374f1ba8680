//! `door_ref_v1`: the chapter-3 door opening as the author's reference experiment defines it
//! (thesis Sec. 3.6.1, Appendix A.1.3; `cbfinn/gps` `experiments/mjc_door_opening_pilqr`), on
//! the scene rewritten from its `pr2_arm3d_door.xml`.
//!
//! - State (38 values, the reference's order): the seven joint positions (six arm joints,
//!   the door hinge), their velocities, the four end-effector points (finger top, finger
//!   bottom, above the handle, inside the handle) and their velocities — finite differences
//!   over each control step, as the reference computes them (`fd:` observations).
//! - Start: the arm at the reference's x0 (0, 0.5, 0, −0.6, −0.2, 0), door closed, at rest.
//! - Conditions: the robot's base shifted by the reference's four offsets (0 or 0.1 m in x
//!   and y, the corners of the square); the reset distribution draws the offset uniformly
//!   in that square (the thesis' 100 random test positions).
//! - Cost, the reference's `CostSum` with weights 0.1, 5, 1: (1) the door hinge's distance
//!   to −1.0 rad, ½ w_t (q + 1)² with w_t = 5((t+1)/T)² (`CostState`, `RAMP_QUADRATIC`,
//!   `evall1l2term` with l2 = 1, l1 = 0); (2) `CostLinWP`: for the first 25 steps the finger
//!   bottom − above-handle point, then the finger top − above-handle and finger bottom −
//!   handle together, each ½‖d‖² + 0.1 √(10⁻⁵ + ‖d‖²); (3) the torque penalty 0.1 · ½ Σ
//!   5·10⁻⁵ / g_i u_i² with the reference's PR2 gains g.
//! - Success: the hinge within 0.2 rad of −1.0 rad at the last step.
//!
//! There is no scripted controller (the reference has none): it holds still.

use super::{Data, Task, reference_state_names};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// The reference's base offsets (x, y) in metres, conditions 0–3.
pub const DOOR_REF_OFFSETS: [[f64; 2]; 4] = [[0.0, 0.0], [0.0, 0.1], [0.1, 0.0], [0.1, 0.1]];
/// The hinge angle the cost asks for (rad).
pub const DOOR_REF_TARGET: f64 = -1.0;
/// Success: the final hinge angle within this of the target (rad).
pub const DOOR_REF_TOLERANCE: f64 = 0.2;
/// The reference's PR2 gains (`PR2_GAINS`), which scale its torque penalty per joint.
pub const PR2_GAINS: [f64; 6] = [3.09, 1.08, 0.393, 0.674, 0.152, 0.098];

const JOINTS: [&str; 7] = [
    "r_shoulder_pan_joint",
    "r_shoulder_lift_joint",
    "r_upper_arm_roll_joint",
    "r_elbow_flex_joint",
    "r_wrist_flex_joint",
    "r_wrist_roll_joint",
    "door_hinge",
];
/// The reference's x0 joint angles.
const X0: [f64; 7] = [0.0, 0.5, 0.0, -0.6, -0.2, 0.0, 0.0];
const POINTS: [&str; 4] = ["link_top", "link_bottom", "above_handle", "handle"];
const HORIZON: usize = 100;
/// `waypoint_time` 0.25 of T = 100.
const ABOVE_STEPS: usize = 25;

/// The reference door-opening task.
#[derive(Debug, Clone)]
pub struct DoorRefTask {
    base_mocap: usize,
    base_home: [f64; 3],
    qpos: [usize; 7],
}

impl DoorRefTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let (base_body, base_mocap) = lookup_mocap(model, "base")?;
        let mut qpos = [0; 7];
        for (q, j) in qpos.iter_mut().zip(JOINTS) {
            *q = model.jnt_qposadr()[lookup(model, ObjKind::Joint, j)?] as usize;
        }
        let p = model.body_pos()[base_body];
        Ok(Self {
            base_mocap,
            base_home: [p[0], p[1], p[2]],
            qpos,
        })
    }

    fn place(&self, data: &mut Data, offset: [f64; 2]) {
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        for (q, v) in self.qpos.iter().zip(X0) {
            data.qpos_mut()[*q] = v;
        }
        let h = self.base_home;
        data.mocap_pos_mut()[self.base_mocap] = [h[0] + offset[0], h[1] + offset[1], h[2]];
    }
}

fn point_diff(a: &str, b: &str) -> Vec<Component> {
    Component::axes(&format!("site:{a}"), &format!("site:{b}"), &["x", "y", "z"])
}

impl Task for DoorRefTask {
    fn name(&self) -> &str {
        "door_ref_v1"
    }
    fn frame_skip(&self) -> usize {
        5
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn fixed_conditions(&self) -> usize {
        DOOR_REF_OFFSETS.len()
    }
    fn apply_condition(&self, data: &mut Data, index: usize) {
        self.place(data, DOOR_REF_OFFSETS[index % DOOR_REF_OFFSETS.len()]);
    }
    fn observation_names(&self) -> Vec<String> {
        reference_state_names(&JOINTS, &POINTS)
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        self.place(
            data,
            [rng.random_range(0.0..=0.1), rng.random_range(0.0..=0.1)],
        );
    }
    fn cost(&self) -> CostSpec {
        let reach = LossTerm {
            alpha: 1.0,
            beta: 0.1,
            gamma: 1e-5,
            shape: closedloop_core::LossShape::Sqrt,
        };
        let mut inside = point_diff("link_top", "above_handle");
        inside.extend(point_diff("link_bottom", "handle"));
        CostSpec {
            terms: vec![
                // First: the headline distance is |hinge − target|.
                CostTerm {
                    name: "hinge".into(),
                    kind: TermKind::State {
                        loss: LossTerm::new(1.0, 0.0),
                        z: vec![Component::minus_const("qpos:door_hinge", DOOR_REF_TARGET)],
                    },
                    weight: Schedule::QuadraticRamp {
                        scale: 5.0,
                        horizon: HORIZON,
                    },
                },
                CostTerm {
                    name: "above_handle".into(),
                    kind: TermKind::State {
                        loss: reach,
                        z: point_diff("link_bottom", "above_handle"),
                    },
                    weight: Schedule::Window {
                        weight: 1.0,
                        from: 0,
                        to: ABOVE_STEPS,
                    },
                },
                CostTerm {
                    name: "in_handle".into(),
                    kind: TermKind::State {
                        loss: reach,
                        z: inside,
                    },
                    weight: Schedule::Window {
                        weight: 1.0,
                        from: ABOVE_STEPS,
                        to: HORIZON,
                    },
                },
                CostTerm {
                    name: "torque".into(),
                    kind: TermKind::WeightedAction {
                        weights: PR2_GAINS.iter().map(|g| 0.5 * 5e-5 / g).collect(),
                    },
                    weight: Schedule::Constant(0.1),
                },
            ],
        }
    }
    fn success(&self, data: &Data) -> bool {
        (data.qpos()[self.qpos[6]] - DOOR_REF_TARGET).abs() <= DOOR_REF_TOLERANCE
    }
    fn scripted_action(&self, _data: &Data, _t: usize) -> Vec<f64> {
        vec![0.0; 6]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{MujocoEnv, Scene};
    use closedloop_core::{Env, ResolvedCost};

    #[test]
    fn conditions_shift_the_base_the_cost_binds_and_torque_moves_the_arm() {
        let scene = Scene::load("door_ref_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        let spec = env.spec().clone();
        assert_eq!(spec.observation.dim(), 38);
        assert_eq!(spec.action.dim(), 6);
        assert!((spec.dt_s - 0.05).abs() < 1e-12);
        let cost = ResolvedCost::resolve(env.cost_spec(), &spec.observation.names).expect("cost");
        let x: Vec<Vec<f64>> = (0..4)
            .map(|c| {
                let s = env.condition_state(c).expect("condition");
                env.set_state(&s).expect("restore");
                env.observe()
            })
            .collect();
        // The finger's points move with the base by the reference's offsets; the handle not.
        for (c, off) in DOOR_REF_OFFSETS.iter().enumerate() {
            assert!((x[c][14] - x[0][14] - off[0]).abs() < 1e-9, "condition {c}");
            assert!((x[c][15] - x[0][15] - off[1]).abs() < 1e-9, "condition {c}");
            assert_eq!(x[c][23..26], x[0][23..26]);
            assert_eq!(x[c][..7], X0);
        }
        assert!((cost.distance(&x[0]).expect("distance") - 1.0).abs() < 1e-12);
        // At rest with no torque the arm stays (no gravity); torque moves it.
        let s = env.condition_state(0).expect("condition");
        env.set_state(&s).expect("restore");
        for _ in 0..5 {
            env.step(&[0.0; 6]).expect("step");
        }
        let still = env.observe();
        assert!(
            still[..6]
                .iter()
                .zip(&X0)
                .all(|(a, b)| (a - b).abs() < 0.05),
            "{still:?}"
        );
        for _ in 0..5 {
            env.step(&[10.0, 0.0, 0.0, 0.0, 0.0, 0.0]).expect("step");
        }
        assert!(
            (env.observe()[0] - still[0]).abs() > 0.05,
            "the pan joint turned"
        );
        // Per-joint torque weights: 0.1 · ½ · 5e-5 / g.
        let d = cost.action_diag(0, 6);
        assert!((d[5] - 0.1 * 0.5 * 5e-5 / 0.098).abs() < 1e-15);
    }
}
