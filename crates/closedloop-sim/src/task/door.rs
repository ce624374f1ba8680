//! `door_v1`: a 6-DoF arm with a hook opens a door (thesis Sec. 3.6.1, Appendix A.1.3).
//! Cost, as in the thesis: (1) the hinge angle's distance to −1.0 rad, l(z) with α = 1,
//! β = 0, weighted 5·(t/T)² so it takes over as the episode goes on; (2) a time-varying reach
//! term, weight 1 — for the first 25 steps the hook tip to a point above the handle, then
//! the hook tip to inside the handle (α = 10, β = 0.1, as the gripper pusher's reach term;
//! the thesis does not give these two); (3) a small torque penalty (1e-4). Reset: the
//! robot's base uniform in a 10 cm square in front of the door, the arm near its folded
//! pose; the four corners of the square are the hand-placed training conditions.
//! 100 steps of 0.05 s. The scripted controller hooks the handle but opens the door from
//! only some corners; opening it reliably is left to trajectory optimisation.

use super::reach::JtReach;
use super::{Data, Task, action_term, norm};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Arm joints, in actuator order.
const JOINTS: [&str; 6] = [
    "shoulder_yaw",
    "shoulder_pitch",
    "elbow",
    "wrist_roll",
    "wrist_pitch",
    "wrist_yaw",
];
/// The folded start pose.
const HOME: [f64; 6] = [0.0, -0.6, 1.4, 0.0, -0.8, 0.0];
/// Half-side of the square the base is placed in (m).
const HALF_SQUARE: f64 = 0.05;
/// Steps of the "above the handle" phase.
const ABOVE_STEPS: usize = 25;
const HORIZON: usize = 100;

/// The door-opening task.
#[derive(Debug, Clone)]
pub struct DoorTask {
    base_mocap: usize,
    hinge_qpos: usize,
    arm_qpos: Vec<usize>,
    above: usize,
    inside: usize,
    reach: JtReach,
    wrist_dofs: Vec<usize>,
    gears: Vec<f64>,
}

impl DoorTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let (_, base_mocap) = lookup_mocap(model, "base")?;
        let joint = |n: &str| lookup(model, ObjKind::Joint, n);
        let gear =
            |a: &str| lookup(model, ObjKind::Actuator, a).map(|i| model.actuator_gear()[i][0]);
        let mut arm_qpos = Vec::new();
        let mut dofs = Vec::new();
        let mut gears = Vec::new();
        for j in JOINTS {
            let id = joint(j)?;
            arm_qpos.push(model.jnt_qposadr()[id] as usize);
            dofs.push((model.jnt_dofadr()[id] as usize, gear(j)?));
            gears.push(gear(j)?);
        }
        let wrist_dofs: Vec<usize> = dofs[3..].iter().map(|d| d.0).collect();
        dofs.truncate(3);
        let ee = lookup(model, ObjKind::Site, "ee")?;
        Ok(Self {
            base_mocap,
            hinge_qpos: model.jnt_qposadr()[joint("hinge")?] as usize,
            arm_qpos,
            above: lookup(model, ObjKind::Site, "handle_above")?,
            inside: lookup(model, ObjKind::Site, "handle_inside")?,
            reach: JtReach {
                site: ee,
                dofs,
                kp: 300.0,
                kd: 30.0,
                kq: 1.0,
                axes: [true, true, true],
            },
            wrist_dofs,
            gears,
        })
    }

    fn place(&self, data: &mut Data, base: [f64; 2], arm_noise: &[f64]) {
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        for (k, &q) in self.arm_qpos.iter().enumerate() {
            data.qpos_mut()[q] = HOME[k] + arm_noise.get(k).copied().unwrap_or(0.0);
        }
        data.qpos_mut()[self.hinge_qpos] = 0.0;
        data.mocap_pos_mut()[self.base_mocap] = [base[0], base[1], 0.0];
    }
}

fn reach_term(name: &str, site: &str, from: usize, to: usize) -> CostTerm {
    CostTerm {
        name: name.into(),
        kind: TermKind::State {
            loss: LossTerm::new(10.0, 0.1),
            z: Component::axes("site:ee", &format!("site:{site}"), &["x", "y", "z"]),
        },
        weight: Schedule::Window {
            weight: 1.0,
            from,
            to,
        },
    }
}

impl Task for DoorTask {
    fn name(&self) -> &str {
        "door_v1"
    }
    fn frame_skip(&self) -> usize {
        10
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn observation_names(&self) -> Vec<String> {
        let mut n: Vec<String> = JOINTS
            .iter()
            .chain(&["hinge"])
            .map(|j| format!("qpos:{j}"))
            .collect();
        n.extend(JOINTS.iter().chain(&["hinge"]).map(|j| format!("qvel:{j}")));
        for site in ["ee", "handle_above", "handle_inside"] {
            n.extend(["x", "y", "z"].iter().map(|a| format!("site:{site}:{a}")));
        }
        n
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        let base = [
            rng.random_range(-HALF_SQUARE..HALF_SQUARE),
            rng.random_range(-HALF_SQUARE..HALF_SQUARE),
        ];
        let noise: Vec<f64> = (0..6).map(|_| rng.random_range(-0.05..0.05)).collect();
        self.place(data, base, &noise);
    }
    fn cost(&self) -> CostSpec {
        CostSpec {
            terms: vec![
                CostTerm {
                    name: "door_angle".into(),
                    kind: TermKind::State {
                        loss: LossTerm::new(1.0, 0.0),
                        z: vec![Component::minus_const("qpos:hinge", -1.0)],
                    },
                    weight: Schedule::QuadraticRamp {
                        scale: 5.0,
                        horizon: HORIZON,
                    },
                },
                reach_term("reach_above", "handle_above", 0, ABOVE_STEPS),
                reach_term("reach_inside", "handle_inside", ABOVE_STEPS, HORIZON),
                action_term("torque", 1e-4),
            ],
        }
    }
    fn fixed_conditions(&self) -> usize {
        4
    }
    fn apply_condition(&self, data: &mut Data, index: usize) {
        let s = HALF_SQUARE;
        let corners = [[-s, -s], [-s, s], [s, -s], [s, s]];
        self.place(data, corners[index % 4], &[]);
    }
    fn success(&self, data: &Data) -> bool {
        data.qpos()[self.hinge_qpos] < -0.5
    }
    fn scripted_action(&self, data: &Data, t: usize) -> Vec<f64> {
        // Hook over the handle, drop in, then pull towards the base (the pull rarely opens
        // the door: the Jacobian-transpose controller lets the hook ride up the bar).
        let above = data.site_xpos()[self.above];
        let inside = data.site_xpos()[self.inside];
        let ee = data.site_xpos()[self.reach.site];
        let target = if t < ABOVE_STEPS {
            above
        } else if norm(&[ee[0] - inside[0], ee[1] - inside[1], ee[2] - inside[2]]) > 0.03 && t < 45
        {
            inside
        } else {
            [inside[0] - 0.12, inside[1], inside[2] - 0.02]
        };
        // Shoulder and elbow drive the hook tip; the wrist keeps the hook upright
        // (roll = yaw = 0, pitch cancelling shoulder pitch + elbow).
        let mut a = self.reach.controls(data, &target);
        let q = |k: usize| data.qpos()[self.arm_qpos[k]];
        let wanted = [0.0, -(q(1) + q(2)), 0.0];
        for k in 0..3 {
            let tau = 20.0 * (wanted[k] - q(3 + k)) - 2.0 * data.qvel()[self.wrist_dofs[k]];
            a.push((tau / self.gears[3 + k]).clamp(-1.0, 1.0));
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use crate::{MujocoEnv, Scene};
    use closedloop_core::Env;

    /// The handle is within reach and the door can be pulled open by the hook: the scripted
    /// controller hooks the handle from most corners and opens the door from at least one.
    /// (It is not a reliable opener — that is what trajectory optimisation learns, as for the
    /// gripper pusher's push.)
    #[test]
    fn scripted_controller_hooks_the_handle_and_can_open_the_door() {
        let scene = Scene::load("door_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        let names = env.spec().observation.names.clone();
        let at = |n: &str| names.iter().position(|m| m == n).expect("name");
        let (hinge, ee, inside) = (
            at("qpos:hinge"),
            at("site:ee:x"),
            at("site:handle_inside:x"),
        );
        let (mut hooked, mut opened) = (0, 0);
        for c in 0..4 {
            let state = env.condition_state(c).expect("condition");
            env.set_state(&state).expect("set");
            let (mut closest, mut obs) = (f64::INFINITY, env.observe());
            for _ in 0..100 {
                let a = env.scripted_action();
                obs = env.step(&a).expect("step").obs;
                let d = (0..3)
                    .map(|k| (obs[ee + k] - obs[inside + k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                closest = closest.min(d);
            }
            eprintln!(
                "condition {c}: closest {closest:.3} m, hinge {:.3} rad",
                obs[hinge]
            );
            assert!(
                (-1.65..0.1).contains(&obs[hinge]),
                "hinge out of range: {}",
                obs[hinge]
            );
            hooked += usize::from(closest < 0.03);
            opened += usize::from(obs[hinge] < -0.5);
        }
        assert!(hooked >= 3, "hooked the handle from {hooked}/4 corners");
        assert!(opened >= 1, "opened the door from {opened}/4 corners");
    }
}
