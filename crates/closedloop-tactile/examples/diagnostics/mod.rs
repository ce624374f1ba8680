//! What the regrasp diagnostics share: one object's grasps of a dataset, the predictor
//! that judges regrasps (the balanced SVM on the combined descriptor, as in
//! `table4.1-regrasp`), and the count of failed random grasps that one regrasp saves —
//! over the same random grasps in every diagnostic (trial i's pose from seed 500 + i), so
//! that their counts compare. Not an example itself: each diagnostic includes it with
//! `mod diagnostics;` and uses the parts it needs.
#![allow(dead_code)]

use closedloop_core::seed::rng_from_seed;
use closedloop_tactile::dataset::GraspTrial;
use closedloop_tactile::hand::{GraspObject, GraspRecord, HandSim, MountPose, TrialConfig};
use closedloop_tactile::{
    GraspFeatureConfig, GraspSequence, PolicyInputConfig, StabilityPredictor, SvmConfig,
    TactileError,
};

/// One object's trials of a dataset, in dataset order, with their sequences and outcomes.
pub struct ObjectGrasps<'a> {
    pub trials: Vec<&'a GraspTrial>,
    pub seqs: Vec<&'a GraspSequence>,
    pub held: Vec<bool>,
}

/// The trials of `o` in `data`.
pub fn object_grasps(data: &[GraspTrial], o: GraspObject) -> ObjectGrasps<'_> {
    let trials: Vec<&GraspTrial> = data.iter().filter(|t| t.object == o).collect();
    ObjectGrasps {
        seqs: trials.iter().map(|t| &t.sequence).collect(),
        held: trials.iter().map(|t| t.held).collect(),
        trials,
    }
}

/// Tactile ST-HMP plus the pooled force-torque and finger angles.
pub fn combined_features() -> GraspFeatureConfig {
    GraspFeatureConfig {
        with_state: true,
        ..GraspFeatureConfig::default()
    }
}

/// The predictor that judges regrasps, trained on all of `g`: combined features, the
/// SVM with balanced classes, the policies reading `inputs`.
pub fn regrasp_predictor(
    o: GraspObject,
    g: &ObjectGrasps<'_>,
    inputs: &PolicyInputConfig,
) -> Result<StabilityPredictor, TactileError> {
    let svm = SvmConfig {
        balanced: true,
        ..SvmConfig::default()
    };
    StabilityPredictor::train(
        o.name(),
        &g.seqs,
        &g.held,
        &combined_features(),
        &svm,
        inputs,
    )
}

/// Of `trials` random grasps of `o` (trial i's pose from seed 500 + i), those that fail
/// the shake are each made again and regrasped once by each of `corrections`
/// corrections, then shaken; correction v is `correct(v, pose, record of the grasp made
/// again)`. Returns the failed grasps and how many each correction saved.
pub fn saves_per_correction(
    sim: &mut HandSim,
    cfg: &TrialConfig,
    o: GraspObject,
    trials: usize,
    corrections: usize,
    mut correct: impl FnMut(usize, &MountPose, &GraspRecord) -> Result<MountPose, TactileError>,
) -> Result<(usize, Vec<usize>), TactileError> {
    let (mut failed, mut saved) = (0, vec![0usize; corrections]);
    for i in 0..trials {
        let pose = cfg.random_pose(o, 1.0, &mut rng_from_seed(500 + i as u64));
        sim.grasp(pose)?;
        if sim.shake()? {
            continue;
        }
        failed += 1;
        for (v, n) in saved.iter_mut().enumerate() {
            let rec = sim.grasp(pose)?;
            let adjustment = correct(v, &pose, &rec)?;
            sim.regrasp(&adjustment)?;
            *n += usize::from(sim.shake()?);
        }
    }
    Ok((failed, saved))
}
