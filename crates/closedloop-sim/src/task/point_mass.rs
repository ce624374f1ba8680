//! `point_mass_v1`: a 2-D point mass reaches a random target. Cost: l(z) with
//! z = mass − target, α = 1, β = 1 (Eq. A.1), plus a small control penalty. Reset: mass
//! uniform in ±0.2 m at rest, target uniform in ±0.2 m. 100 steps of 0.02 s.

use super::{Data, Task, action_term, dist, norm, state_term};
use crate::SimError;
use crate::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, LossTerm};
use mujoco_rs::prelude::MjModel;
use rand::RngExt;

/// The point-mass reaching task.
#[derive(Debug, Clone)]
pub struct PointMassTask {
    mass: usize,
    target_body: usize,
    target_mocap: usize,
    loss: LossTerm,
}

impl PointMassTask {
    /// Resolves the scene's names.
    pub fn new(model: &MjModel) -> Result<Self, SimError> {
        let (target_body, target_mocap) = lookup_mocap(model, "target")?;
        Ok(Self {
            mass: lookup(model, ObjKind::Site, "mass")?,
            target_body,
            target_mocap,
            loss: LossTerm::new(1.0, 1.0),
        })
    }

    fn error(&self, data: &Data) -> Vec<f64> {
        dist(
            &data.site_xpos()[self.mass][..2],
            &data.xpos()[self.target_body][..2],
        )
    }
}

impl Task for PointMassTask {
    fn name(&self) -> &str {
        "point_mass_v1"
    }
    fn frame_skip(&self) -> usize {
        2
    }
    fn max_episode_steps(&self) -> usize {
        100
    }
    fn observation_names(&self) -> Vec<String> {
        [
            "qpos:x",
            "qpos:y",
            "qvel:x",
            "qvel:y",
            "body:target:x",
            "body:target:y",
        ]
        .map(String::from)
        .to_vec()
    }
    fn reset(&self, data: &mut Data, rng: &mut Rng) {
        for q in data.qpos_mut() {
            *q = rng.random_range(-0.2..0.2);
        }
        data.qvel_mut().fill(0.0);
        data.mocap_pos_mut()[self.target_mocap] = [
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
            0.02,
        ];
    }
    fn cost(&self) -> CostSpec {
        // The mass's site sits at its body's origin, which the slide joints move from (0, 0).
        CostSpec {
            terms: vec![
                state_term(
                    "distance",
                    1.0,
                    self.loss,
                    Component::axes("qpos", "body:target", &["x", "y"]),
                ),
                action_term("control", 1e-2),
            ],
        }
    }
    fn success(&self, data: &Data) -> bool {
        norm(&self.error(data)) < 0.01
    }
    fn scripted_action(&self, data: &Data, _t: usize) -> Vec<f64> {
        // PD on the position error; the slide joints' damping (0.5 N·s/m) helps.
        let e = self.error(data);
        (0..2)
            .map(|k| (-20.0 * e[k] - 1.0 * data.qvel()[k]).clamp(-1.0, 1.0))
            .collect()
    }
}
