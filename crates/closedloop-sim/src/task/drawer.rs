//! `drawer_v1`: a 7-DoF velocity-controlled arm with a two-finger gripper opens a cabinet
//! drawer (thesis Sec. 7.4.1, Table A.3).
//!
//! Reward: minus the Table A.3 terms that the cost layer can express — 0.5 · ‖ee − handle‖
//! (the end-effector-to-handle L2 distance), 0.07 · the angular misalignment of the gripper
//! with the handle (the gripper's axis, as ee − ee_back, against the handle's outward normal
//! +y; both 0.1 m long, so this is ≈ 0.1 · the angle in rad), 0.4 · the opening still missing
//! to [`OPEN_TARGET_M`], and 0.005 · ‖u‖². Not expressed: Table A.3's 0.005 bonus for keeping
//! both fingers around the handle (the cost layer has no contact indicator; the distance term
//! already pulls the fingers there). Success: the drawer opened by ≥ [`SUCCESS_OPEN_M`].
//!
//! Observation (25): the 7 arm joint angles and velocities, the left finger's opening, the
//! drawer's opening, and the ee, ee_back and handle site positions. SimOpt's discrepancy uses
//! the thesis' 10 of them (joint angles + handle position). Reset: the arm at its home pose
//! with ±0.05 rad noise per joint, gripper open, drawer closed. 100 steps of 0.05 s (the
//! thesis' episodes are 150 steps; this arm reaches the handle sooner).

use super::{Data, Task, action_term, dls};
use crate::SimError;
use crate::probe::{ObjKind, lookup};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Arm joints, in actuator order.
pub const DRAWER_JOINTS: [&str; 7] = [
    "joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7",
];
/// The home pose: the gripper horizontal, pointing at the cabinet, ≈ 0.09 m short of the
/// handle.
const HOME: [f64; 7] = [0.0, -0.7, 0.0, 1.6, 0.0, -0.9, 0.0];
/// Opening the reward asks for (m).
pub const OPEN_TARGET_M: f64 = 0.2;
/// Opening that counts as success (m).
pub const SUCCESS_OPEN_M: f64 = 0.1;
const HORIZON: usize = 100;

/// The drawer-opening task.
#[derive(Debug, Clone)]
pub struct DrawerTask {
    arm_qpos: Vec<usize>,
    arm_dofs: Vec<usize>,
    finger_qpos: [usize; 2],
    drawer_qpos: usize,
    ee: usize,
    handle: usize,
}

impl DrawerTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let joint = |n: &str| lookup(model, ObjKind::Joint, n);
        let mut arm_qpos = Vec::new();
        let mut arm_dofs = Vec::new();
        for j in DRAWER_JOINTS {
            let id = joint(j)?;
            arm_qpos.push(model.jnt_qposadr()[id] as usize);
            arm_dofs.push(model.jnt_dofadr()[id] as usize);
        }
        Ok(Self {
            arm_qpos,
            arm_dofs,
            finger_qpos: [
                model.jnt_qposadr()[joint("finger_l")?] as usize,
                model.jnt_qposadr()[joint("finger_r")?] as usize,
            ],
            drawer_qpos: model.jnt_qposadr()[joint("drawer")?] as usize,
            ee: lookup(model, ObjKind::Site, "ee")?,
            handle: lookup(model, ObjKind::Site, "handle")?,
        })
    }

    /// Joint velocities moving the ee towards `target` with the gripper's axis turning
    /// towards world +y (see [`super::dls`]).
    fn reach(&self, data: &Data, target: [f64; 3]) -> Vec<f64> {
        dls::reach(data, self.ee, &self.arm_dofs, target, [0.0, 1.0, 0.0])
    }
}

fn axis_term(axis: &str, offset: f64) -> Component {
    Component {
        plus: format!("site:ee:{axis}"),
        minus: Some(format!("site:ee_back:{axis}")),
        offset,
        extra: Vec::new(),
    }
}

impl Task for DrawerTask {
    fn name(&self) -> &str {
        "drawer_v1"
    }
    fn frame_skip(&self) -> usize {
        10
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn observation_names(&self) -> Vec<String> {
        let mut n: Vec<String> = DRAWER_JOINTS.iter().map(|j| format!("qpos:{j}")).collect();
        n.extend(DRAWER_JOINTS.iter().map(|j| format!("qvel:{j}")));
        n.push("qpos:finger_l".into());
        n.push("qpos:drawer".into());
        for site in ["ee", "ee_back", "handle"] {
            n.extend(["x", "y", "z"].iter().map(|a| format!("site:{site}:{a}")));
        }
        n
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        for (k, &q) in self.arm_qpos.iter().enumerate() {
            data.qpos_mut()[q] = HOME[k] + rng.random_range(-0.05..0.05);
        }
        for &f in &self.finger_qpos {
            data.qpos_mut()[f] = 0.04;
        }
    }
    fn cost(&self) -> CostSpec {
        let l2 = LossTerm::new(0.0, 1.0);
        CostSpec {
            terms: vec![
                CostTerm {
                    name: "handle_distance".into(),
                    kind: TermKind::State {
                        loss: l2,
                        z: Component::axes("site:ee", "site:handle", &["x", "y", "z"]),
                    },
                    weight: Schedule::Constant(0.5),
                },
                CostTerm {
                    name: "alignment".into(),
                    kind: TermKind::State {
                        loss: l2,
                        // (ee − ee_back) − 0.1 ŷ: zero when the gripper points along +y.
                        z: vec![
                            axis_term("x", 0.0),
                            axis_term("y", 0.1),
                            axis_term("z", 0.0),
                        ],
                    },
                    weight: Schedule::Constant(0.07),
                },
                CostTerm {
                    name: "opening".into(),
                    kind: TermKind::State {
                        loss: l2,
                        z: vec![Component::minus_const("qpos:drawer", OPEN_TARGET_M)],
                    },
                    weight: Schedule::Constant(0.4),
                },
                action_term("action", 0.005),
            ],
        }
    }
    fn success(&self, data: &Data) -> bool {
        data.qpos()[self.drawer_qpos] >= SUCCESS_OPEN_M
    }
    fn scripted_action(&self, data: &Data, t: usize) -> Vec<f64> {
        // Approach in front of the handle, move onto it, close, pull back along −y.
        let h = data.site_xpos()[self.handle];
        let (target, grip) = match t {
            0..25 => ([h[0], h[1] - 0.07, h[2]], 1.0),
            25..50 => (h, 1.0),
            50..58 => (h, -1.0),
            // Pull until the drawer is 0.22 m out (its limit is 0.25 m: pulling against the
            // stop would pry the fingers open).
            _ => {
                let missing = (0.22 - data.qpos()[self.drawer_qpos]).clamp(0.0, 0.1);
                ([h[0], h[1] - missing, h[2]], -1.0)
            }
        };
        let mut a = self.reach(data, target);
        a.push(grip);
        a
    }
}

#[cfg(test)]
mod tests {
    use crate::{MujocoEnv, Scene};
    use closedloop_core::Env;

    /// The scene is solvable as built: the scripted grasp-and-pull opens the drawer from
    /// several reset seeds, also with the cabinet moved sideways by a body-position override
    /// (the SimOpt experiments' offsets and beyond).
    #[test]
    fn scripted_controller_opens_the_drawer() {
        let scene = Scene::load("drawer_v1").expect("scene");
        for x in [0.0, 0.22, -0.22, 0.3] {
            let at: crate::Override = format!("body.pos:cabinet={x},0.85,0")
                .parse()
                .expect("override");
            let mut env = MujocoEnv::new(&scene, &[at]).expect("env");
            let names = env.spec().observation.names.clone();
            let drawer = names.iter().position(|n| n == "qpos:drawer").expect("name");
            let mut opened = 0;
            for seed in 0..3 {
                let mut obs = env.reset(seed).expect("reset");
                for _ in 0..100 {
                    let a = env.scripted_action();
                    obs = env.step(&a).expect("step").obs;
                }
                eprintln!("cabinet x {x}, seed {seed}: opening {:.3} m", obs[drawer]);
                opened += usize::from(obs[drawer] >= super::SUCCESS_OPEN_M);
            }
            assert!(
                opened >= 2,
                "cabinet at x = {x}: opened from {opened}/3 seeds"
            );
        }
    }

    /// A stiffness that makes the integrator blow up is reported as divergence: MuJoCo's own
    /// answer is to reset the state to qpos0 silently, which would look like a valid step.
    #[test]
    fn a_blown_up_step_is_an_error_not_a_silent_reset() {
        let scene = Scene::load("drawer_v1").expect("scene");
        let stiff: crate::Override = "joint.stiffness:joint4=1e9".parse().expect("override");
        let mut env = MujocoEnv::new(&scene, &[stiff]).expect("env");
        env.reset(0).expect("reset");
        let zero = vec![0.0; env.spec().action.dim()];
        let err = (0..5)
            .find_map(|_| env.step(&zero).err())
            .expect("diverges");
        assert!(err.to_string().contains("diverged"), "{err}");
    }
}
