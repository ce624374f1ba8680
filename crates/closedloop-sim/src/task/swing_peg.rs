//! `swing_peg_v1`: a 7-DoF velocity-controlled arm swings a peg hanging on a soft rope into
//! a hole tilted by 45° (thesis Sec. 7.4.1, Table A.4).
//!
//! Reward: minus Table A.4's terms — 10 · the L1 distance between the peg's centre and its
//! fully-inserted position (site `hole`; three per-axis |·| terms), 4 · their L2 distance,
//! and 0.7 · ‖u‖². Not expressed: Table A.4's 0.1 bonus for a solved task (the cost layer
//! has no indicator; the distance terms are smallest exactly there). Success: the peg's
//! centre within [`SUCCESS_RADIUS_M`] of `hole`, i.e. the peg lies inside the tube.
//!
//! Observation (26): the 7 arm joint angles and velocities, the ee, peg and hole site
//! positions, and the peg's velocity (sensor `peg_vel`). SimOpt's discrepancy uses the
//! joint angles and the peg's position (Table A.4); Table A.4's "peg position in the
//! previous timestep" is carried by the peg's velocity. Reset: the arm at its home pose with
//! ±0.05 rad noise per joint (so the rope starts slightly off vertical and swings), the
//! rope straight. 100 steps of 0.05 s (the thesis' episodes are 150 steps).

use super::{Data, Task, action_term, dls, state_term};
use crate::SimError;
use crate::probe::{ObjKind, lookup};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, LossTerm};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// Arm joints, in actuator order (the same arm as `drawer_v1`).
pub const SWING_PEG_JOINTS: [&str; 7] = super::DRAWER_JOINTS;
/// The home pose: the hand horizontal with the ee at (0, 0.55, 0.88) m, so the peg hangs
/// 3.5 cm short of the hole's mouth and 16 cm above it.
const HOME: [f64; 7] = [0.0, -0.743, 0.0, 1.253, 0.0, -0.51, 0.0];
/// Distance of the peg's centre from its fully-inserted position that counts as inside (m).
pub const SUCCESS_RADIUS_M: f64 = 0.025;
const HORIZON: usize = 100;
/// Height of the ee above the peg's centre when the rope hangs straight (m): rope mount
/// 0.02 + 8 segments × 0.04 + peg centre 0.042.
const HANG_M: f64 = 0.382;

/// The swing-peg-in-hole task.
#[derive(Debug, Clone)]
pub struct SwingPegTask {
    arm_qpos: Vec<usize>,
    arm_dofs: Vec<usize>,
    ee: usize,
    peg: usize,
    hole: usize,
    mouth: usize,
}

impl SwingPegTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let mut arm_qpos = Vec::new();
        let mut arm_dofs = Vec::new();
        for j in SWING_PEG_JOINTS {
            let id = lookup(model, ObjKind::Joint, j)?;
            arm_qpos.push(model.jnt_qposadr()[id] as usize);
            arm_dofs.push(model.jnt_dofadr()[id] as usize);
        }
        lookup(model, ObjKind::Sensor, "peg_vel")?;
        let site = |n: &str| lookup(model, ObjKind::Site, n);
        Ok(Self {
            arm_qpos,
            arm_dofs,
            ee: site("ee")?,
            peg: site("peg")?,
            hole: site("hole")?,
            mouth: site("mouth")?,
        })
    }
}

fn peg_minus_hole(axis: &str) -> Vec<Component> {
    vec![Component {
        plus: format!("site:peg:{axis}"),
        minus: Some(format!("site:hole:{axis}")),
        offset: 0.0,
        extra: Vec::new(),
    }]
}

impl Task for SwingPegTask {
    fn name(&self) -> &str {
        "swing_peg_v1"
    }
    fn frame_skip(&self) -> usize {
        25
    }
    fn max_episode_steps(&self) -> usize {
        HORIZON
    }
    fn observation_names(&self) -> Vec<String> {
        let mut n: Vec<String> = SWING_PEG_JOINTS
            .iter()
            .map(|j| format!("qpos:{j}"))
            .collect();
        n.extend(SWING_PEG_JOINTS.iter().map(|j| format!("qvel:{j}")));
        for site in ["ee", "peg", "hole"] {
            n.extend(["x", "y", "z"].iter().map(|a| format!("site:{site}:{a}")));
        }
        n.extend((0..3).map(|i| format!("sensor:peg_vel:{i}")));
        n
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        data.qpos_mut().fill(0.0);
        data.qvel_mut().fill(0.0);
        for (k, &q) in self.arm_qpos.iter().enumerate() {
            data.qpos_mut()[q] = HOME[k] + rng.random_range(-0.05..0.05);
        }
    }
    fn cost(&self) -> CostSpec {
        let l1 = LossTerm::new(0.0, 1.0);
        let mut terms: Vec<_> = ["x", "y", "z"]
            .iter()
            .map(|a| state_term(&format!("l1_{a}"), 10.0, l1, peg_minus_hole(a)))
            .collect();
        terms.push(state_term(
            "l2",
            4.0,
            l1,
            Component::axes("site:peg", "site:hole", &["x", "y", "z"]),
        ));
        terms.push(action_term("action", 0.7));
        CostSpec { terms }
    }
    fn success(&self, data: &Data) -> bool {
        let p = data.site_xpos()[self.peg];
        let h = data.site_xpos()[self.hole];
        let d2: f64 = (0..3).map(|i| (p[i] - h[i]).powi(2)).sum();
        d2.sqrt() <= SUCCESS_RADIUS_M
    }
    fn scripted_action(&self, data: &Data, t: usize) -> Vec<f64> {
        // Hold the peg 7 cm above the hole's mouth while damping its swing (the rope's mount
        // follows the peg's horizontal offset), then lower it through the mouth; the tube's
        // lower wall turns it to 45° and it slides in.
        let mouth = data.site_xpos()[self.mouth];
        let p = data.site_xpos()[self.peg];
        let e = data.site_xpos()[self.ee];
        let above = [mouth[0], mouth[1], mouth[2] + 0.07 + HANG_M];
        let (drop, forward, damp) = match t {
            0..35 => (0.0, 0.0, 1.0),
            35..70 => (
                (t - 35) as f64 / 35.0 * 0.12,
                (t - 35) as f64 / 35.0 * 0.01,
                1.0,
            ),
            _ => (0.16, 0.01, 0.0),
        };
        let target = [
            above[0] + damp * (p[0] - e[0]),
            above[1] + forward + damp * (p[1] - e[1]),
            above[2] - drop,
        ];
        dls::reach(data, self.ee, &self.arm_dofs, target, [0.0, 1.0, 0.0])
    }
}

#[cfg(test)]
mod tests {
    use crate::{MujocoEnv, Scene};
    use closedloop_core::Env;

    /// The scene is solvable as built: the scripted swing-damp-and-lower controller puts the
    /// peg into the hole from most reset seeds, and a policy that does nothing does not.
    #[test]
    fn scripted_controller_inserts_the_peg() {
        let scene = Scene::load("swing_peg_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        let mut inserted = 0;
        for seed in 0..6 {
            env.reset(seed).expect("reset");
            let mut last = None;
            for _ in 0..100 {
                let a = env.scripted_action();
                last = Some(env.step(&a).expect("step"));
            }
            let s = last.expect("steps").info.success;
            eprintln!("seed {seed}: inserted {s}");
            inserted += usize::from(s);
        }
        assert!(inserted >= 5, "inserted from {inserted}/6 seeds");
        env.reset(0).expect("reset");
        let zero = vec![0.0; 7];
        let mut s = false;
        for _ in 0..100 {
            s = env.step(&zero).expect("step").info.success;
        }
        assert!(!s, "the peg must not fall into the hole by itself");
    }
}
