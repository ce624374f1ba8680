//! `pour_v1`: pouring granular beads (the pouring analogue of thesis Sec. 5.3.2 / 5.4.1,
//! for Time-Contrastive Networks).
//!
//! Instance (reset): the source container (35 beads inside) and the recipient cup are each
//! moved by up to ±3 cm in x and y from their nominal places; the gantry robot holds the
//! source (its weld active) at the grasp pose; the demonstrator's hand is parked under the
//! table. Actions: the four gantry servos' targets (x, y, z in m, roll in rad; roll < 0
//! tilts the source towards the recipient). 100 steps of 0.05 s (5 s, the thesis' sequence
//! length).
//!
//! The cost here is a privileged reference (the source's mouth over the recipient, small
//! action cost) for baselines and tests; the thesis' robot learns pouring from the TCN
//! reward of a video instead, which `closedloop-tcn` adds. Success: at least half of the
//! beads in the recipient at the end. [`pour_labels`] reads the five attributes of the
//! thesis' Table 5.3 from the simulator state, for whichever embodiment holds the source.
//!
//! Scripted demonstrator (privileged): lift, carry the mouth over the recipient, tilt to
//! −2 rad, hold while the beads run out, tilt back.

mod actors;

pub use actors::{PourActor, ROBOT_PARK};

use super::{Data, Task};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Nominal source position on the table (m; the recipient stands at y = +0.10).
const SOURCE: [f64; 2] = [0.0, -0.10];
/// Half-range of the two containers' placement (m).
const PLACE: f64 = 0.03;
/// The palm's offset from the source's origin at the grasp (the welds' relpose, inverted).
const GRASP: [f64; 3] = [-0.06, 0.0, 0.05];
/// Container geometry (m): source radius and height, recipient radius and height.
const SOURCE_R: f64 = 0.037;
const SOURCE_H: f64 = 0.095;
const RECIPIENT_R: f64 = 0.045;
const RECIPIENT_H: f64 = 0.07;
/// Horizontal mouth-to-recipient distance within which the source counts as in pouring
/// distance (m).
pub const POURING_DISTANCE_M: f64 = 0.08;
/// Speed above which a bead outside both containers counts as flowing (m/s).
const FLOW_SPEED: f64 = 0.1;
const HORIZON: usize = 100;

/// The five pouring attributes of thesis Table 5.3, and the counts behind them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PourLabels {
    /// An embodiment holds the source.
    pub hand_contact: bool,
    /// The source's mouth is within [`POURING_DISTANCE_M`] of the recipient, horizontally.
    pub within_pouring_distance: bool,
    /// The source's angle as the thesis labels it, by the nearest of 90° (upright), 45°,
    /// 0° (horizontal) and −45°: classes 0, 1, 2, 3.
    pub angle_class: u8,
    /// Beads are falling between the containers.
    pub flowing: bool,
    /// The recipient holds at least one bead.
    pub recipient_has_beads: bool,
    /// Beads in the recipient.
    pub in_recipient: usize,
    /// Beads in the source.
    pub in_source: usize,
}

/// The pouring task.
#[derive(Debug, Clone)]
pub struct PourTask {
    source: usize,
    recipient: usize,
    beads: Vec<usize>,
    robot_qpos: [usize; 4],
    robot_hold: usize,
    hand_hold: usize,
    hand_mocap: usize,
}

impl PourTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let body = |n: &str| lookup(model, ObjKind::Body, n);
        let joint = |n: &str| -> Result<usize, SimError> {
            Ok(model.jnt_qposadr()[lookup(model, ObjKind::Joint, n)?] as usize)
        };
        let eq = |n: &str| lookup(model, ObjKind::Equality, n);
        let beads: Vec<usize> = (0..)
            .map_while(|k| body(&format!("bead{k}")).ok())
            .collect();
        if beads.is_empty() {
            // Resolving bead0 again gives the error that lists the bodies there are.
            body("bead0")?;
        }
        Ok(Self {
            source: body("source")?,
            recipient: body("recipient")?,
            beads,
            robot_qpos: [
                joint("robot_x")?,
                joint("robot_y")?,
                joint("robot_z")?,
                joint("robot_roll")?,
            ],
            robot_hold: eq("robot_hold")?,
            hand_hold: eq("hand_hold")?,
            hand_mocap: lookup_mocap(model, "hand")?.1,
        })
    }

    /// The beads' body ids.
    pub fn beads(&self) -> &[usize] {
        &self.beads
    }

    /// The attributes of the current state.
    pub fn labels(&self, data: &Data) -> PourLabels {
        pour_labels(self, data)
    }
}

/// Which of the four labelled angles (90°, 45°, 0°, −45°) the tilt θ from upright (rad) is
/// nearest to: the container's angle is 90° − θ.
fn angle_class(tilt: f64) -> u8 {
    let angle = 90.0 - tilt.to_degrees();
    [90.0, 45.0, 0.0, -45.0]
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - angle).abs().total_cmp(&(b.1 - angle).abs()))
        .map_or(0, |(i, _)| i as u8)
}

/// `p` in the frame of body `b` (rotation R = xmat, row-major).
fn local(data: &Data, b: usize, p: [f64; 3]) -> [f64; 3] {
    let (o, r) = (data.xpos()[b], data.xmat()[b]);
    let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
    [0, 1, 2].map(|j| r[j] * d[0] + r[3 + j] * d[1] + r[6 + j] * d[2])
}

fn inside(l: [f64; 3], radius: f64, height: f64) -> bool {
    l[0].hypot(l[1]) < radius && (-0.005..height).contains(&l[2])
}

/// The five attributes of thesis Table 5.3 in the current state.
pub fn pour_labels(task: &PourTask, data: &Data) -> PourLabels {
    let (mut in_source, mut in_recipient, mut flowing) = (0, 0, false);
    let nv_adr = data.model().body_dofadr();
    for &b in &task.beads {
        let p = data.xpos()[b];
        let in_s = inside(local(data, task.source, p), SOURCE_R, SOURCE_H);
        let in_r = inside(local(data, task.recipient, p), RECIPIENT_R, RECIPIENT_H);
        in_source += usize::from(in_s);
        in_recipient += usize::from(in_r);
        let dof = nv_adr[b] as usize;
        let v = &data.qvel()[dof..dof + 3];
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        flowing |= !in_s && !in_r && p[2] > 0.012 && speed > FLOW_SPEED;
    }
    let m = data.xmat()[task.source];
    let tilt = m[8].clamp(-1.0, 1.0).acos();
    let mouth = local_inverse(data, task.source, [0.0, SOURCE_R, SOURCE_H]);
    let rc = data.xpos()[task.recipient];
    let eq = data.eq_active();
    PourLabels {
        hand_contact: eq[task.robot_hold] || eq[task.hand_hold],
        within_pouring_distance: (mouth[0] - rc[0]).hypot(mouth[1] - rc[1]) < POURING_DISTANCE_M,
        angle_class: angle_class(tilt),
        flowing,
        recipient_has_beads: in_recipient > 0,
        in_recipient,
        in_source,
    }
}

/// A point given in body `b`'s frame, in world coordinates.
fn local_inverse(data: &Data, b: usize, l: [f64; 3]) -> [f64; 3] {
    let (o, r) = (data.xpos()[b], data.xmat()[b]);
    [0, 1, 2].map(|i| o[i] + r[3 * i] * l[0] + r[3 * i + 1] * l[1] + r[3 * i + 2] * l[2])
}

impl Task for PourTask {
    fn name(&self) -> &str {
        "pour_v1"
    }
    fn frame_skip(&self) -> usize {
        25
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn observation_names(&self) -> Vec<String> {
        let mut n = Vec::new();
        for k in ["qpos", "qvel"] {
            for j in ["robot_x", "robot_y", "robot_z", "robot_roll"] {
                n.push(format!("{k}:{j}"));
            }
        }
        for s in ["source_mouth", "recipient_centre"] {
            n.extend(["x", "y", "z"].map(|a| format!("site:{s}:{a}")));
        }
        n
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        let mut r = || rng.random_range(-PLACE..PLACE);
        let (ds, dr) = ([r(), r()], [r(), r()]);
        let (free, rq, q0) = {
            let m = data.model();
            let adr = |b: usize| m.jnt_qposadr()[m.body_jntadr()[b] as usize] as usize;
            let free: Vec<usize> = self
                .beads
                .iter()
                .chain([&self.source])
                .map(|&b| adr(b))
                .collect();
            (free, adr(self.recipient), m.qpos0().to_vec())
        };
        let q = data.qpos_mut();
        q.copy_from_slice(&q0);
        // The source and its beads move together; the recipient on its own.
        for f in free {
            q[f] += ds[0];
            q[f + 1] += ds[1];
        }
        q[rq] += dr[0];
        q[rq + 1] += dr[1];
        let s = [SOURCE[0] + ds[0], SOURCE[1] + ds[1]];
        let [x, y, z, roll] = self.robot_qpos;
        q[x] = s[0] + GRASP[0];
        q[y] = s[1] + GRASP[1];
        q[z] = GRASP[2];
        q[roll] = 0.0;
        data.qvel_mut().fill(0.0);
        data.mocap_pos_mut()[self.hand_mocap] = [0.0, 0.0, -0.5];
        let eq = data.eq_active_mut();
        eq[self.robot_hold] = true;
        eq[self.hand_hold] = false;
    }
    fn cost(&self) -> CostSpec {
        CostSpec {
            terms: vec![
                CostTerm {
                    name: "mouth_over_recipient".into(),
                    kind: TermKind::State {
                        loss: LossTerm::new(1.0, 0.1),
                        z: Component::axes(
                            "site:source_mouth",
                            "site:recipient_centre",
                            &["x", "y"],
                        ),
                    },
                    weight: Schedule::Constant(1.0),
                },
                super::action_term("servo", 1e-3),
            ],
        }
    }
    fn success(&self, data: &Data) -> bool {
        2 * self.labels(data).in_recipient >= self.beads.len()
    }
    fn scripted_action(&self, data: &Data, t: usize) -> Vec<f64> {
        let rc = data.xpos()[self.recipient];
        // The mouth (3.7 cm in front of the source's axis) over the recipient's centre
        // once tilted: the source's axis 8.5 cm short of it in y.
        let over = [rc[0] + GRASP[0], rc[1] - 0.085, 0.20];
        let roll = match t {
            0..30 => 0.0,
            30..60 => -2.0 * (t - 30) as f64 / 30.0,
            60..78 => -2.0,
            78..92 => -2.0 * (92 - t) as f64 / 14.0,
            _ => 0.0,
        };
        if t < 12 {
            let q = data.qpos();
            let [x, y, _, _] = self.robot_qpos;
            return vec![q[x], q[y], 0.20, 0.0];
        }
        vec![over[0], over[1], over[2], roll]
    }
}
