//! Diagnostic: can a failed grasp be fixed by a regrasp at all? For random grasps of the
//! cylinder and the box that fail the shake, the same grasp is made again and regrasped
//! (a) by the oracle correction back to the nominal pose and (b) by no adjustment, then
//! shaken. Prints how many of the failed grasps each regrasp saves.
//!
//! `cargo run -p closedloop-tactile --example regrasp_oracle [TRIALS]`

mod diagnostics;

use closedloop_sim::Scene;
use closedloop_tactile::TactileError;
use closedloop_tactile::hand::{GraspObject, HandSim, MountPose, TrialConfig};
use diagnostics::saves_per_correction;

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
        let (failed, saved) = saves_per_correction(&mut sim, &cfg, o, trials, 2, |v, pose, _| {
            let back: MountPose = std::array::from_fn(|k| nominal[k] - pose[k]);
            Ok(if v == 0 { back } else { [0.0; 6] })
        })?;
        let (oracle, zero) = (saved[0], saved[1]);
        println!(
            "{}: {failed} of {trials} random grasps failed; regrasped back to the nominal pose \
             {oracle} held, regrasped in place {zero} held",
            o.name()
        );
    }
    Ok(())
}
