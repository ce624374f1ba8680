//! The regrasp world of the simulated hand (Sec. 4.4.2, 4.5.2): random top grasps with the
//! thesis' pose noise, regrasps by an adjustment of the last grasp's pose, the shake — the
//! [`GraspWorld`] that `regrasp::learn_regrasp` learns on. A grasp is judged by a
//! [`StabilityPredictor`]; the policy's features are its principal components.

use super::config::{GraspObject, MountPose};
use super::sim::{GraspRecord, HandSim};
use crate::TactileError;
use crate::predictor::StabilityPredictor;
use crate::regrasp::{ADJUSTMENT_DIMS, Grasp, GraspWorld};
use closedloop_core::seed::{Rng, rng_from_seed};
use serde::Serialize;

/// Counts of what the world simulated.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct WorldStats {
    /// Random grasps made.
    pub grasps: usize,
    /// Regrasps made.
    pub regrasps: usize,
    /// Shakes made.
    pub shakes: usize,
    /// Simulated time (s).
    pub simulated_s: f64,
}

/// The hand, its predictor, and the random grasps' generator.
pub struct HandWorld<'a> {
    sim: HandSim,
    predictor: &'a StabilityPredictor,
    rng: Rng,
    noise_scale: f64,
    /// What has been simulated so far.
    pub stats: WorldStats,
    /// The last grasp's record.
    pub last: Option<GraspRecord>,
}

impl<'a> HandWorld<'a> {
    /// Random grasps of `sim`'s object with `noise_scale` × the protocol's noise, drawn
    /// from `seed`.
    pub fn new(
        sim: HandSim,
        predictor: &'a StabilityPredictor,
        noise_scale: f64,
        seed: u64,
    ) -> Self {
        Self {
            sim,
            predictor,
            rng: rng_from_seed(seed),
            noise_scale,
            stats: WorldStats::default(),
            last: None,
        }
    }

    /// The object grasped.
    pub fn object(&self) -> GraspObject {
        self.sim.object()
    }

    /// The next random pose (what [`GraspWorld::random_grasp`] grasps at).
    pub fn next_pose(&mut self) -> MountPose {
        let o = self.sim.object();
        self.sim
            .config()
            .random_pose(o, self.noise_scale, &mut self.rng)
    }

    /// A grasp at `pose` from a fresh trial.
    pub fn grasp_at(&mut self, pose: MountPose) -> Result<Grasp, TactileError> {
        let rec = self.sim.grasp(pose)?;
        self.stats.grasps += 1;
        self.stats.simulated_s += self.sim.config().grasp_s();
        self.judge(rec)
    }

    fn judge(&mut self, rec: GraspRecord) -> Result<Grasp, TactileError> {
        let a = self.predictor.assess(&rec.sequence)?;
        self.last = Some(rec);
        Ok(Grasp {
            features: a.components,
            predicted_stable: a.decision > 0.0,
        })
    }
}

impl GraspWorld for HandWorld<'_> {
    fn random_grasp(&mut self) -> Result<Grasp, TactileError> {
        let pose = self.next_pose();
        self.grasp_at(pose)
    }

    fn regrasp(&mut self, adjustment: &[f64; ADJUSTMENT_DIMS]) -> Result<Grasp, TactileError> {
        let (rec, _) = self.sim.regrasp(adjustment)?;
        self.stats.regrasps += 1;
        self.stats.simulated_s += self.sim.config().regrasp_s();
        self.judge(rec)
    }

    fn shake(&mut self) -> Result<bool, TactileError> {
        self.stats.shakes += 1;
        self.stats.simulated_s += self.sim.config().shake_total_s();
        self.sim.shake()
    }
}
