//! What the two visuomotor tasks of thesis Sec. 2.5 (`arm7_door_v1`, `arm7_pickplace_v1`)
//! share: the torque-controlled 7-DoF arm with its gripper, the robot-state observation the
//! visuomotor policy may see (Fig. 2.2's "robot configuration": joint angles and velocities,
//! the gripper opening and velocity, three end-effector points — 25 numbers), the home pose,
//! the 9-D pose labels of three points, and the scripted controller's torque layer (joint
//! velocities from damped least squares, tracked by τ = M (q̇* − q̇) / 0.1 s + D q̇* through the gears).

use super::{Data, dls};
use crate::SimError;
use crate::probe::{ObjKind, lookup};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Arm joints, in actuator order (the gripper is the eighth actuator).
pub const ARM7_JOINTS: [&str; 7] = [
    "joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7",
];
/// The home pose: the gripper horizontal, pointing forward at shoulder height.
pub const ARM7_HOME: [f64; 7] = [0.0, -0.7, 0.0, 1.6, 0.0, -0.9, 0.0];
/// Time constant (s) of the scripted controller's joint-velocity tracking.
const TRACK_S: f64 = 0.1;

/// The robot-state observation names (25): what the visuomotor policy sees besides images.
pub fn robot_state_names() -> Vec<String> {
    let mut n: Vec<String> = ARM7_JOINTS.iter().map(|j| format!("qpos:{j}")).collect();
    n.extend(ARM7_JOINTS.iter().map(|j| format!("qvel:{j}")));
    n.push("qpos:finger_l".into());
    n.push("qvel:finger_l".into());
    n.extend(site_points(&["ee", "ee_top", "ee_side"]));
    n
}

/// `site:<s>:x|y|z` for each site.
pub fn site_points<S: AsRef<str>>(sites: &[S]) -> Vec<String> {
    sites
        .iter()
        .flat_map(|s| ["x", "y", "z"].map(|a| format!("site:{}:{a}", s.as_ref())))
        .collect()
}

/// The resolved arm of an `arm7_*` scene.
#[derive(Debug, Clone)]
pub(crate) struct Arm7 {
    pub qpos: Vec<usize>,
    pub dofs: Vec<usize>,
    pub gears: Vec<f64>,
    pub fingers: [usize; 2],
    pub ee: usize,
}

impl Arm7 {
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let joint = |n: &str| lookup(model, ObjKind::Joint, n);
        let (mut qpos, mut dofs, mut gears) = (Vec::new(), Vec::new(), Vec::new());
        for j in ARM7_JOINTS {
            let id = joint(j)?;
            qpos.push(model.jnt_qposadr()[id] as usize);
            dofs.push(model.jnt_dofadr()[id] as usize);
            gears.push(model.actuator_gear()[lookup(model, ObjKind::Actuator, j)?][0]);
        }
        lookup(model, ObjKind::Actuator, "gripper")?;
        Ok(Self {
            qpos,
            dofs,
            gears,
            fingers: [
                model.jnt_qposadr()[joint("finger_l")?] as usize,
                model.jnt_qposadr()[joint("finger_r")?] as usize,
            ],
            ee: lookup(model, ObjKind::Site, "ee")?,
        })
    }

    /// Arm at home with uniform noise of ±`noise` rad per joint, at rest, gripper open.
    pub fn home(&self, data: &mut Data, rng: &mut Rng, noise: f64) {
        for (k, &q) in self.qpos.iter().enumerate() {
            let n = if noise > 0.0 {
                rng.random_range(-noise..noise)
            } else {
                0.0
            };
            data.qpos_mut()[q] = ARM7_HOME[k] + n;
        }
        for &d in &self.dofs {
            data.qvel_mut()[d] = 0.0;
        }
        for &f in &self.fingers {
            data.qpos_mut()[f] = 0.04;
        }
    }

    /// Controls (7 arm torques, then the gripper command in [-1, 1]) moving the ee to
    /// `target` with the gripper frame turning to (x, z).
    pub fn controls(
        &self,
        data: &Data,
        target: [f64; 3],
        x: [f64; 3],
        z: [f64; 3],
        gripper: f64,
    ) -> Vec<f64> {
        let qd = dls::reach_frame(data, self.ee, &self.dofs, target, x, z);
        // τ = M (q̇* − q̇) / T_c: the arm's own inertia sets the gain, so the loop stays
        // stable at 20 Hz on the light wrist joints as well as on the shoulder.
        let nv = data.model().ffi().nv as usize;
        let mut m = vec![0.0; nv * nv];
        if data.full_m(&mut m).is_err() {
            m.iter_mut().step_by(nv + 1).for_each(|v| *v = 0.1);
        }
        let dv: Vec<f64> = self
            .dofs
            .iter()
            .zip(&qd)
            .map(|(&d, want)| want - data.qvel()[d])
            .collect();
        let mut u: Vec<f64> = self
            .dofs
            .iter()
            .zip(&self.gears)
            .map(|(&r, gear)| {
                let tau: f64 = self
                    .dofs
                    .iter()
                    .zip(&dv)
                    .map(|(&c, e)| m[r * nv + c] * e)
                    .sum::<f64>()
                    / TRACK_S
                    + data.model().dof_damping()[r]
                        * qd[self.dofs.iter().position(|&d| d == r).unwrap_or(0)];
                (tau / gear).clamp(-1.0, 1.0)
            })
            .collect();
        u.push(gripper.clamp(-1.0, 1.0));
        u
    }
}

/// The cost shape both visuomotor tasks share (thesis Sec. 2.5.1): a goal term l(z) with
/// α = 1, β = 0.1 on `z`, weighted 10·(t/T)², plus small joint-velocity (1e-3) and torque
/// (1e-3) costs.
pub(crate) fn goal_cost(name: &str, z: Vec<Component>, horizon: usize) -> CostSpec {
    CostSpec {
        terms: vec![
            CostTerm {
                name: name.into(),
                kind: TermKind::State {
                    loss: LossTerm::new(1.0, 0.1),
                    z,
                },
                weight: Schedule::QuadraticRamp {
                    scale: 10.0,
                    horizon,
                },
            },
            joint_velocity_term(1e-3),
            super::action_term("torque", 1e-3),
        ],
    }
}

/// Pose-label names: the object's three points, then the end-effector's three.
pub(crate) fn pose_labels(object: [&str; 3]) -> Vec<String> {
    site_points(&[object[0], object[1], object[2], "ee", "ee_top", "ee_side"])
}

/// A small quadratic penalty on the arm's joint velocities (the thesis' joint-velocity cost).
fn joint_velocity_term(weight: f64) -> CostTerm {
    CostTerm {
        name: "joint_velocity".into(),
        kind: TermKind::State {
            loss: LossTerm::new(1.0, 0.0),
            z: ARM7_JOINTS
                .iter()
                .map(|j| Component::minus_const(&format!("qvel:{j}"), 0.0))
                .collect(),
        },
        weight: Schedule::Constant(weight),
    }
}

/// Horizontal unit vector from `from` to `to`.
pub(crate) fn heading(from: [f64; 3], to: [f64; 3]) -> [f64; 3] {
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let n = (dx * dx + dy * dy).sqrt().max(1e-9);
    [dx / n, dy / n, 0.0]
}

/// A mocap quaternion (w, x, y, z) for a yaw about world z.
pub(crate) fn yaw_quat(yaw: f64) -> [f64; 4] {
    [(0.5 * yaw).cos(), 0.0, 0.0, (0.5 * yaw).sin()]
}
