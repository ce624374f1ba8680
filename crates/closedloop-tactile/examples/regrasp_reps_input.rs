//! Diagnostic: REPS regrasp learning (Fig. 4.4) on one object with either policy input —
//! the 5 whitened principal components of the combined descriptor (`descriptor`, the
//! thesis' input) or of its standardised non-tactile part (`state`). The predictor (the
//! balanced SVM on the combined descriptor) is trained on the dataset's grasps of the
//! object and judges the regrasps. Prints the mean reward per update. PRIOR overrides
//! REPS's `prior_samples` (the weight of the old covariance in its refit).
//!
//! `cargo run -p closedloop-tactile --example regrasp_reps_input -- DATASET [SOURCE] [OBJECT] [UPDATES] [PRIOR]`

mod diagnostics;

use closedloop_sim::Scene;
use closedloop_tactile::dataset::read_trials;
use closedloop_tactile::evaluate::evaluate;
use closedloop_tactile::hand::{GraspObject, HandSim, HandWorld, TrialConfig};
use closedloop_tactile::{
    InputSource, PolicyInputConfig, RegraspConfig, TactileError, learn_regrasp,
};
use diagnostics::{object_grasps, regrasp_predictor};

fn main() -> Result<(), TactileError> {
    let mut args = std::env::args().skip(1);
    let usage = || {
        TactileError::Config("usage: DATASET [descriptor|state] [OBJECT] [UPDATES] [PRIOR]".into())
    };
    let path = args.next().ok_or_else(usage)?;
    let source =
        InputSource::parse(&args.next().unwrap_or_else(|| "state".into())).ok_or_else(usage)?;
    let o =
        GraspObject::parse(&args.next().unwrap_or_else(|| "cylinder".into())).ok_or_else(usage)?;
    let updates = args.next().and_then(|s| s.parse().ok()).unwrap_or(8);
    let prior: Option<f64> = args.next().and_then(|s| s.parse().ok());
    let trials = read_trials(std::path::Path::new(&path))?;
    let inputs = PolicyInputConfig {
        source,
        components: 5,
    };
    let pred = regrasp_predictor(o, &object_grasps(&trials, o), &inputs)?;
    let scene = Scene::load("hand3_tactile_v1").map_err(|e| TactileError::Sim(e.to_string()))?;
    let sim = HandSim::new(&scene, o, TrialConfig::default())?;
    let mut world = HandWorld::new(sim, &pred, 1.0, 4);
    let mut cfg = RegraspConfig {
        updates,
        seed: 3,
        ..RegraspConfig::default()
    };
    if let Some(n0) = prior {
        cfg.reps.prior_samples = n0;
    }
    let run = learn_regrasp(&mut world, &cfg)?;
    let r: Vec<String> = run.mean_reward.iter().map(|v| format!("{v:.3}")).collect();
    println!(
        "{}, {source:?} input, prior samples {}: REPS mean reward per update [{}]",
        o.name(),
        cfg.reps.prior_samples,
        r.join(", ")
    );
    println!(
        "learned W (6 × 5, rows x y z roll pitch yaw): {:?}",
        run.policy(5)?
            .weights
            .iter()
            .map(|w| (w * 1e3).round() / 1e3)
            .collect::<Vec<_>>()
    );
    let policy = run.policy(5)?;
    let sim = HandSim::new(&scene, o, TrialConfig::default())?;
    let mut eval_world = HandWorld::new(sim, &pred, 1.0, 77);
    let e = evaluate(&mut eval_world, &policy, 100, 3, &|_, _| {})?;
    println!(
        "learned mean policy on 100 random grasps: {} held without regrasp, within 0/1/2/3 \
         regrasps {:?} (first grasp predicted stable {})",
        e.held_without_regrasp, e.held_within, e.predicted_stable_first
    );
    Ok(())
}
