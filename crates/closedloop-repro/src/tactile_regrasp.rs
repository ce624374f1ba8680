//! Sec. 4.5 / Fig. 4.4 / Table 4.1 on the simulated hand (`hand3_tactile_v1`):
//!
//! 1. random top grasps of the cylinder, box, ball and novel object with the thesis' pose
//!    noise, lifted and shaken (the grasp set);
//! 2. per object, the grasp-stability SVM on ST-HMP descriptors, 5-fold cross-validated —
//!    tactile only and tactile + pooled force-torque / finger angles (Sec. 4.5.1); the
//!    dictionary is learned on the object's grasps without their labels;
//! 3. per training object (cylinder, box, ball), the predictor that judges its grasps —
//!    the SVM on tactile + force-torque / finger-angle descriptors with balanced classes
//!    (stable grasps are rare on some objects) — and a linear regrasp policy on 5 principal
//!    components learned by REPS (100 regrasps per update in `full`; Fig. 4.4), then
//!    evaluated — no regrasp, within 1 / 2 / 3 regrasps (Table 4.1); its corrections of
//!    the grasp set's failed grasps are the transfer set (Sec. 4.5.3);
//! 4. the general policy (20 shared components → 20 tanh → 6, Levenberg–Marquardt with
//!    early stopping) on the pooled transfer set, evaluated with one regrasp on every
//!    object, the novel one included, judged by a predictor trained on the three training
//!    objects only.
//!
//! The objects' jobs run `threads` at a time; every job has its own seed.

use crate::tactile_report::{self, ObjectResult, Outcome};
use crate::workers::map_in_threads;
use crate::{Budget, Report, ReproError};
use closedloop_core::seed::SeedSeq;
use closedloop_sim::Scene;
use closedloop_tactile::dataset::GraspTrial;
use closedloop_tactile::evaluate::evaluate;
use closedloop_tactile::hand::{
    CollectSpec, GraspObject, HandSim, HandWorld, SCENE, TrialConfig, collect,
};
use closedloop_tactile::transfer::{MIN_PAIRS, TransferSet, transfer_set};
use closedloop_tactile::{
    GeneralPolicyConfig, GraspFeatureConfig, GraspFeatures, GraspSequence, InputSource, KsvdConfig,
    PolicyInputConfig, RegraspConfig, StabilityPredictor, SvmConfig, TactileError, cross_validate,
    learn_regrasp,
};
use std::time::Instant;

/// What each budget spends.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Protocol {
    /// Random grasps per object in the grasp set.
    pub grasps_per_object: usize,
    /// K-SVD iterations.
    pub ksvd_iterations: usize,
    /// REPS updates per object.
    pub updates: usize,
    /// Regrasps per REPS update.
    pub samples_per_update: usize,
    /// Evaluation trials per object and policy.
    pub eval_trials: usize,
    /// Cross-validation folds.
    pub folds: usize,
    /// What the regrasp policies read (the thesis: the whole descriptor).
    pub policy_input: InputSource,
}

impl Protocol {
    /// The protocol of `budget` with the policies reading `policy_input`.
    pub fn of(budget: Budget, policy_input: InputSource) -> Self {
        Self {
            grasps_per_object: budget.pick(12, 100, 500),
            ksvd_iterations: budget.pick(2, 6, 10),
            updates: budget.pick(1, 4, 8),
            samples_per_update: budget.pick(6, 40, 100),
            eval_trials: budget.pick(4, 40, 100),
            folds: budget.pick(3, 5, 5),
            policy_input,
        }
    }
}

fn tactile(e: TactileError) -> ReproError {
    ReproError::Usage(format!("tactile: {e}"))
}

fn features_cfg(p: &Protocol, with_state: bool) -> GraspFeatureConfig {
    GraspFeatureConfig {
        ksvd: KsvdConfig {
            iterations: p.ksvd_iterations,
            ..KsvdConfig::default()
        },
        with_state,
        ..GraspFeatureConfig::default()
    }
}

/// One set of grasps described by a dictionary learned on them (without their labels).
struct Described {
    features: GraspFeatures,
    x: Vec<Vec<f64>>,
    held: Vec<bool>,
}

fn describe(
    trials: &[&GraspTrial],
    p: &Protocol,
    with_state: bool,
) -> Result<Described, ReproError> {
    let seqs: Vec<&GraspSequence> = trials.iter().map(|t| &t.sequence).collect();
    let features = GraspFeatures::learn(&seqs, &features_cfg(p, with_state)).map_err(tactile)?;
    Ok(Described {
        x: features.describe_all(&seqs).map_err(tactile)?,
        held: trials.iter().map(|t| t.held).collect(),
        features,
    })
}

/// Cross-validated accuracy of the (plain) SVM on the descriptors.
fn cv_accuracy(d: &Described, p: &Protocol, seed: u64) -> Result<Option<f64>, ReproError> {
    let svm = SvmConfig {
        seed,
        ..SvmConfig::default()
    };
    match cross_validate(&d.x, &d.held, p.folds, &svm) {
        Ok(cv) => Ok(Some(cv.accuracy)),
        // Too few failures or successes for the folds: reported as missing, not as 0.
        Err(TactileError::DegenerateFold(_)) => Ok(None),
        Err(e) => Err(tactile(e)),
    }
}

/// The predictor that judges grasps during regrasping (combined features, balanced
/// classes) with `components` principal components, from descriptors made with the
/// combined features.
fn predictor(
    name: &str,
    d: Described,
    components: usize,
    source: InputSource,
    seed: u64,
) -> Result<StabilityPredictor, ReproError> {
    let svm = SvmConfig {
        seed,
        balanced: true,
        ..SvmConfig::default()
    };
    let inputs = PolicyInputConfig {
        source,
        components: components.min(d.x.len().saturating_sub(1)).max(1),
    };
    StabilityPredictor::with_features(name, d.features, &d.x, &d.held, &svm, &inputs)
        .map_err(tactile)
}

/// Runs the reproduction with the regrasp policies reading `policy_input`.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    policy_input: InputSource,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let p = Protocol::of(budget, policy_input);
    let scene = Scene::load(SCENE)?;
    let cfg = TrialConfig::default();
    let seeds = SeedSeq::new(seed);
    let t0 = Instant::now();
    let spec = CollectSpec {
        objects: GraspObject::ALL.to_vec(),
        trials: p.grasps_per_object,
        noise_scale: 1.0,
        seed: seeds.child(0),
        threads,
    };
    let every = (spec.objects.len() * spec.trials / 10).max(1);
    let trials = collect(&scene, &cfg, &spec, &|done, total| {
        if done % every == 0 || done == total {
            progress(&format!("grasp set: {done}/{total} trials"));
        }
    })
    .map_err(tactile)?;
    let collect_s = t0.elapsed().as_secs_f64();
    let of = |o: GraspObject| trials.iter().filter(|t| t.object == o).collect::<Vec<_>>();

    let training = [GraspObject::Cylinder, GraspObject::Box, GraspObject::Ball];
    let shared_trials: Vec<&GraspTrial> = training.iter().flat_map(|o| of(*o)).collect();
    let shared = predictor(
        "cylinder+box+ball",
        describe(&shared_trials, &p, true)?,
        20,
        policy_input,
        seeds.child(1),
    )?;
    progress("shared predictor trained");

    let t1 = Instant::now();
    let per_object = map_in_threads(&GraspObject::ALL, threads, progress, |&o, say| {
        object_job(
            o,
            &of(o),
            &p,
            &scene,
            &cfg,
            &shared,
            seeds.child(10 + o as u64),
            say,
        )
    })?;
    let learn_s = t1.elapsed().as_secs_f64();

    let mut pooled = TransferSet::default();
    for r in &per_object {
        if let Some(t) = &r.transfer {
            pooled.extend(t.clone());
        }
    }
    // Too few pairs to split (tiny budgets): no general policy, reported as such.
    let general = if pooled.len() < MIN_PAIRS {
        None
    } else {
        let cfg = GeneralPolicyConfig {
            seed: seeds.child(2),
            ..GeneralPolicyConfig::default()
        };
        Some(pooled.fit_general(&cfg).map_err(tactile)?)
    };
    progress(&format!("general policy: {} transfer pairs", pooled.len()));
    let general_eval = match &general {
        Some(g) => Some(map_in_threads(
            &GraspObject::ALL,
            threads,
            progress,
            |&o, _| {
                let sim = HandSim::new(&scene, o, cfg.clone()).map_err(tactile)?;
                let mut world = HandWorld::new(sim, &shared, 1.0, seeds.child(30 + o as u64));
                evaluate(&mut world, &g.policy, p.eval_trials, 1, &|_, _| {}).map_err(tactile)
            },
        )?),
        None => None,
    };
    let wall_s = t0.elapsed().as_secs_f64();
    let outcome = Outcome {
        protocol: p,
        trials: trials.len(),
        collect_s,
        learn_s,
        wall_s,
        threads,
        objects: per_object,
        transfer_pairs: pooled.len(),
        general,
        general_eval,
    };
    tactile_report::report(budget, seed, &outcome)
}

#[allow(clippy::too_many_arguments)]
fn object_job(
    o: GraspObject,
    trials: &[&GraspTrial],
    p: &Protocol,
    scene: &Scene,
    cfg: &TrialConfig,
    shared: &StabilityPredictor,
    seed: u64,
    say: &dyn Fn(&str),
) -> Result<ObjectResult, ReproError> {
    let seeds = SeedSeq::new(seed);
    let held = trials.iter().filter(|t| t.held).count();
    let cv_tactile = cv_accuracy(&describe(trials, p, false)?, p, seeds.child(0))?;
    // The combined descriptors serve the cross-validation and the regrasp predictor.
    let combined = describe(trials, p, true)?;
    let cv_combined = cv_accuracy(&combined, p, seeds.child(1))?;
    say(&format!(
        "{}: {held}/{} held; CV accuracy tactile {cv_tactile:?}, + force/angles {cv_combined:?}",
        o.name(),
        trials.len()
    ));
    let mut result = ObjectResult {
        object: o,
        grasps: trials.len(),
        held,
        cv_tactile,
        cv_combined,
        reps_reward: Vec::new(),
        individual: None,
        transfer: None,
    };
    if o == GraspObject::Novel || held == 0 || held == trials.len() {
        return Ok(result);
    }
    let pred = predictor(o.name(), combined, 5, p.policy_input, seeds.child(2))?;
    let reps = RegraspConfig {
        features: pred.inputs.dims(),
        samples_per_update: p.samples_per_update,
        updates: p.updates,
        seed: seeds.child(3),
        ..RegraspConfig::default()
    };
    let sim = HandSim::new(scene, o, cfg.clone()).map_err(tactile)?;
    let mut world = HandWorld::new(sim, &pred, 1.0, seeds.child(4));
    let run = learn_regrasp(&mut world, &reps).map_err(tactile)?;
    say(&format!(
        "{}: REPS mean reward {:?}",
        o.name(),
        run.mean_reward
    ));
    result.reps_reward = run.mean_reward.clone();
    let policy = run.policy(reps.features).map_err(tactile)?;
    let sim = HandSim::new(scene, o, cfg.clone()).map_err(tactile)?;
    let mut world = HandWorld::new(sim, &pred, 1.0, seeds.child(5));
    result.individual =
        Some(evaluate(&mut world, &policy, p.eval_trials, 3, &|_, _| {}).map_err(tactile)?);
    let failed: Vec<&GraspSequence> = trials
        .iter()
        .filter(|t| !t.held)
        .map(|t| &t.sequence)
        .collect();
    result.transfer = Some(transfer_set(&failed, &pred, &policy, shared).map_err(tactile)?);
    Ok(result)
}
