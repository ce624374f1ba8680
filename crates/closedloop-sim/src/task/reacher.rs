//! `reacher_v1` and `reacher_ref_v1`: a 2-DoF planar arm reaches a random target
//! (Gymnasium's Reacher; thesis Sec. 3.6.1 and Appendix A.1.3). Cost: l(z) with z =
//! fingertip − target, α = 0, β = 1 (Eq. A.1), plus a small torque penalty. Reset: joint
//! angles uniform in ±0.1, target uniform in the disc of radius 0.2 m. 50 steps of 0.02 s.
//!
//! - `reacher_v1` (the project's scene, implicit-fast integration): cos and sin of the
//!   joint angles, joint velocities, fingertip and target positions, and fingertip − target
//!   (x, y), 12 values; joint velocities reset uniform in ±0.1. The angles are observed
//!   through cos/sin, not raw: a policy on the raw, unbounded angles stalled at 0.114 m
//!   where the same PPO run on cos/sin reached 0.026 m (`traj_reproductions.md`).
//! - `reacher_ref_v1` (the reference's `mjc_models/reacher.xml`, which is Gym's, RK4):
//!   Gym's observation in Gym's order — cos and sin of both angles, the target's x, y, the
//!   joint velocities, fingertip − target (x, y, z) — and Gym's ±0.005 velocity reset.

use super::{Data, Task, action_term, dist, norm, state_term};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, LossTerm};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// The reacher task.
#[derive(Debug, Clone)]
pub struct ReacherTask {
    tip: usize,
    target_mocap: usize,
    target_body: usize,
    loss: LossTerm,
    torque_weight: f64,
    links: [f64; 2],
    gears: [f64; 2],
    /// Gym's observation and reset (`reacher_ref_v1`).
    gym: bool,
}

impl ReacherTask {
    /// `reacher_v1`, resolving the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        Self::build(model, false)
    }

    /// `reacher_ref_v1`: Gym's observation and reset.
    pub fn gym(model: &MjModel) -> Result<Self, SimError> {
        Self::build(model, true)
    }

    fn build(model: &MjModel, gym: bool) -> Result<Self, SimError> {
        let tip = lookup(model, ObjKind::Site, "fingertip")?;
        let (target_body, target_mocap) = lookup_mocap(model, "target")?;
        let gear =
            |a: &str| lookup(model, ObjKind::Actuator, a).map(|i| model.actuator_gear()[i][0]);
        let gears = [gear("joint0")?, gear("joint1")?];
        let body1 = lookup(model, ObjKind::Body, "body1")?;
        let tip_body = lookup(model, ObjKind::Body, "fingertip")?;
        let links = [model.body_pos()[body1][0], model.body_pos()[tip_body][0]];
        Ok(Self {
            tip,
            target_mocap,
            target_body,
            loss: LossTerm::new(0.0, 1.0),
            torque_weight: 1e-3,
            links,
            gears,
            gym,
        })
    }
}

impl Task for ReacherTask {
    fn name(&self) -> &str {
        if self.gym {
            "reacher_ref_v1"
        } else {
            "reacher_v1"
        }
    }
    fn frame_skip(&self) -> usize {
        2
    }
    fn max_episode_steps(&self) -> usize {
        50
    }
    fn observation_names(&self) -> Vec<String> {
        let names: &[&str] = if self.gym {
            &[
                "cos:qpos:joint0",
                "cos:qpos:joint1",
                "sin:qpos:joint0",
                "sin:qpos:joint1",
                "body:target:x",
                "body:target:y",
                "qvel:joint0",
                "qvel:joint1",
                "rel:site:fingertip:body:target:x",
                "rel:site:fingertip:body:target:y",
                "rel:site:fingertip:body:target:z",
            ]
        } else {
            &[
                "cos:qpos:joint0",
                "cos:qpos:joint1",
                "sin:qpos:joint0",
                "sin:qpos:joint1",
                "qvel:joint0",
                "qvel:joint1",
                "site:fingertip:x",
                "site:fingertip:y",
                "body:target:x",
                "body:target:y",
                "rel:site:fingertip:body:target:x",
                "rel:site:fingertip:body:target:y",
            ]
        };
        names.iter().map(|n| n.to_string()).collect()
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        for q in data.qpos_mut() {
            *q = rng.random_range(-0.1..0.1);
        }
        let v_max = if self.gym { 0.005 } else { 0.1 };
        for v in data.qvel_mut() {
            *v = rng.random_range(-v_max..v_max);
        }
        let goal = loop {
            let g = [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)];
            if norm(&g) < 0.2 {
                break g;
            }
        };
        data.mocap_pos_mut()[self.target_mocap] = [goal[0], goal[1], 0.01];
    }
    fn cost(&self) -> CostSpec {
        let z = if self.gym {
            ["x", "y"]
                .map(|a| {
                    Component::minus_const(&format!("rel:site:fingertip:body:target:{a}"), 0.0)
                })
                .to_vec()
        } else {
            Component::axes("site:fingertip", "body:target", &["x", "y"])
        };
        CostSpec {
            terms: vec![
                state_term("distance", 1.0, self.loss, z),
                action_term("torque", self.torque_weight),
            ],
        }
    }
    fn success(&self, data: &Data) -> bool {
        norm(&dist(
            &data.site_xpos()[self.tip][..2],
            &data.xpos()[self.target_body][..2],
        )) <= 0.02
    }
    fn scripted_action(&self, data: &Data, _t: usize) -> Vec<f64> {
        // Analytic inverse kinematics of the two links (the elbow branch nearest to the
        // current pose), then joint-space PD: τ = 100 (q* − q) − 20 q̇.
        let g = data.xpos()[self.target_body];
        let q = [data.qpos()[0], data.qpos()[1]];
        let q_star = two_link_ik(self.links, [g[0], g[1]], q);
        (0..2)
            .map(|i| {
                ((100.0 * (q_star[i] - q[i]) - 20.0 * data.qvel()[i]) / self.gears[i])
                    .clamp(-1.0, 1.0)
            })
            .collect()
    }
}

/// Joint angles placing the tip of a planar two-link arm with link lengths `l` at `goal`
/// (clamped to the reachable annulus), choosing the elbow branch and the base angle's
/// 2π-wrap closest to `q`.
fn two_link_ik(l: [f64; 2], goal: [f64; 2], q: [f64; 2]) -> [f64; 2] {
    use std::f64::consts::PI;
    let r2 = goal[0] * goal[0] + goal[1] * goal[1];
    let c = ((r2 - l[0] * l[0] - l[1] * l[1]) / (2.0 * l[0] * l[1])).clamp(-1.0, 1.0);
    let mut best = q;
    let mut best_cost = f64::INFINITY;
    for s in [1.0, -1.0] {
        let q1 = s * c.acos();
        let q0 = goal[1].atan2(goal[0]) - (l[1] * q1.sin()).atan2(l[0] + l[1] * q1.cos());
        let q0 = q[0] + (q0 - q[0] + PI).rem_euclid(2.0 * PI) - PI;
        let cost = (q0 - q[0]).abs() + (q1 - q[1]).abs();
        if cost < best_cost {
            best_cost = cost;
            best = [q0, q1];
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::two_link_ik;

    #[test]
    fn ik_reaches_the_goal() {
        let l = [0.1, 0.11];
        for goal in [[0.15, 0.05], [-0.1, 0.12], [0.02, -0.19]] {
            let q = two_link_ik(l, goal, [0.0, 0.0]);
            let tip = [
                l[0] * q[0].cos() + l[1] * (q[0] + q[1]).cos(),
                l[0] * q[0].sin() + l[1] * (q[0] + q[1]).sin(),
            ];
            assert!(
                (tip[0] - goal[0]).hypot(tip[1] - goal[1]) < 1e-9,
                "{goal:?} -> {tip:?}"
            );
        }
    }
}
