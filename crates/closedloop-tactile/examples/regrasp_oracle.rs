//! Diagnostic: can a failed grasp be fixed by a regrasp at all? For random grasps of the
//! cylinder and the box that fail the shake, the same grasp is made again and regrasped
//! (a) by the oracle correction back to the nominal pose and (b) by no adjustment, then
//! shaken. Prints how many of the failed grasps each regrasp saves.
//!
//! `cargo run -p closedloop-tactile --example regrasp_oracle [TRIALS]`

use closedloop_core::seed::rng_from_seed;
use closedloop_sim::Scene;
use closedloop_tactile::TactileError;
use closedloop_tactile::hand::{GraspObject, HandSim, MountPose, TrialConfig};

fn main() -> Result<(), TactileError> {
    let trials: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(60);
    let cfg = TrialConfig::default();
    let scene = Scene::load("hand3_tactile_v1").map_err(|e| TactileError::Sim(e.to_string()))?;
    for o in [GraspObject::Cylinder, GraspObject::Box] {
        let mut sim = HandSim::new(&scene, o, cfg.clone())?;
        let nominal = cfg.nominal_pose(o);
        let (mut failed, mut oracle, mut zero) = (0, 0, 0);
        for i in 0..trials {
            let pose = cfg.random_pose(o, 1.0, &mut rng_from_seed(500 + i as u64));
            sim.grasp(pose)?;
            if sim.shake()? {
                continue;
            }
            failed += 1;
            let back: MountPose = std::array::from_fn(|k| nominal[k] - pose[k]);
            for (adjustment, count) in [(back, &mut oracle), ([0.0; 6], &mut zero)] {
                sim.grasp(pose)?;
                sim.regrasp(&adjustment)?;
                *count += usize::from(sim.shake()?);
            }
        }
        println!(
            "{}: {failed} of {trials} random grasps failed; regrasped back to the nominal pose \
             {oracle} held, regrasped in place {zero} held",
            o.name()
        );
    }
    Ok(())
}
