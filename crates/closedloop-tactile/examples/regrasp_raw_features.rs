//! Diagnostic: REPS regrasping of the cylinder with another policy input — the 5 whitened
//! principal components of the window means of the 57 electrodes and 13 state values
//! (which keep a grasp's tilt, see `pose_from_touch`) instead of those of the ST-HMP
//! descriptor. The stability predictor (the SVM on the descriptor) still judges grasps.
//!
//! `cargo run -p closedloop-tactile --example regrasp_raw_features -- DATASET [UPDATES]`

mod diagnostics;

use closedloop_sim::Scene;
use closedloop_tactile::dataset::read_trials;
use closedloop_tactile::hand::{GraspObject, HandSim, HandWorld, TrialConfig};
use closedloop_tactile::regrasp::{ADJUSTMENT_DIMS, Grasp, GraspWorld};
use closedloop_tactile::{Pca, PolicyInputConfig, RegraspConfig, TactileError, learn_regrasp};
use diagnostics::{object_grasps, regrasp_predictor};

/// The hand world with the policy's features replaced.
struct RawWorld<'a> {
    inner: HandWorld<'a>,
    pca: Pca,
}

impl RawWorld<'_> {
    fn swap(&self, g: Grasp) -> Result<Grasp, TactileError> {
        let rec = self
            .inner
            .last
            .as_ref()
            .ok_or_else(|| TactileError::Sim("no grasp".into()))?;
        let features = self.pca.transform_whitened(&rec.sequence.window_means())?;
        Ok(Grasp { features, ..g })
    }
}

impl GraspWorld for RawWorld<'_> {
    fn random_grasp(&mut self) -> Result<Grasp, TactileError> {
        let g = self.inner.random_grasp()?;
        self.swap(g)
    }
    fn regrasp(&mut self, a: &[f64; ADJUSTMENT_DIMS]) -> Result<Grasp, TactileError> {
        let g = self.inner.regrasp(a)?;
        self.swap(g)
    }
    fn shake(&mut self) -> Result<bool, TactileError> {
        self.inner.shake()
    }
}

fn main() -> Result<(), TactileError> {
    let path = std::env::args()
        .nth(1)
        .ok_or_else(|| TactileError::Config("usage: DATASET [UPDATES]".into()))?;
    let updates = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8);
    let trials = read_trials(std::path::Path::new(&path))?;
    let o = GraspObject::Cylinder;
    let g = object_grasps(&trials, o);
    let pred = regrasp_predictor(o, &g, &PolicyInputConfig::default())?;
    let raw: Vec<Vec<f64>> = g.seqs.iter().map(|s| s.window_means()).collect();
    let pca = Pca::fit(&raw, 5)?;
    let scene = Scene::load("hand3_tactile_v1").map_err(|e| TactileError::Sim(e.to_string()))?;
    let sim = HandSim::new(&scene, o, TrialConfig::default())?;
    let mut world = RawWorld {
        inner: HandWorld::new(sim, &pred, 1.0, 4),
        pca,
    };
    let cfg = RegraspConfig {
        features: 5,
        updates,
        seed: 3,
        ..RegraspConfig::default()
    };
    let run = learn_regrasp(&mut world, &cfg)?;
    let r: Vec<String> = run.mean_reward.iter().map(|v| format!("{v:.3}")).collect();
    println!(
        "cylinder, raw-mean components: REPS mean reward per update [{}]",
        r.join(", ")
    );
    Ok(())
}
