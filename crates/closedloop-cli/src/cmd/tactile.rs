//! `closedloop tactile ...`: the tactile regrasping pipeline of thesis ch. 4 on the
//! simulated hand — grasp trials into a LeRobot dataset, ST-HMP dictionaries, the
//! stability predictor, REPS regrasp policies, the general policy, and their evaluation.
//! Each step writes JSON artefacts the next one reads; the algorithms live in
//! closedloop-tactile. The policy steps are in `tactile_policy`.

use super::tactile_io::{load_json, object_trials, parse_objects, save_json};
use super::tactile_policy;
use crate::Global;
use crate::progress::bar;
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use closedloop_sim::Scene;
use closedloop_tactile::dataset::{read_trials, write_trials};
use closedloop_tactile::hand::{CollectSpec, SCENE, TrialConfig, collect};
use closedloop_tactile::{
    GraspFeatureConfig, GraspFeatures, GraspSequence, InputSource, KsvdConfig, PolicyInputConfig,
    StabilityPredictor, SvmConfig, cross_validate,
};
use std::path::PathBuf;
use std::time::Instant;

/// Tactile subcommands.
#[derive(Subcommand, Debug)]
pub enum TactileCmd {
    /// Random top grasps with the thesis' pose noise, lifted and shaken, into a dataset.
    Collect(CollectArgs),
    /// Learn an ST-HMP dictionary (K-SVD) on a grasp dataset's tactile patches.
    Features(FeaturesArgs),
    /// Train (and cross-validate) the grasp-stability SVM of one object.
    TrainPredictor(PredictorArgs),
    /// Learn a linear regrasp policy by REPS on the simulated hand.
    TrainRegrasp(RegraspArgs),
    /// Train the general policy on the individual policies' transfer set.
    TrainGeneral(GeneralArgs),
    /// Table 4.1: success without regrasp and within k regrasps of a policy.
    Eval(EvalArgs),
}

/// `tactile collect`
#[derive(Args, Debug)]
pub struct CollectArgs {
    /// Objects (cylinder, box, ball, novel).
    #[arg(long, value_delimiter = ',', default_value = "cylinder,box,ball,novel")]
    pub objects: Vec<String>,
    /// Trials per object.
    #[arg(long, default_value_t = 50)]
    pub trials: usize,
    /// Pose-noise scale (1: 1 cm, 10° roll / pitch, 60° yaw).
    #[arg(long, default_value_t = 1.0)]
    pub noise: f64,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Dataset folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing dataset.
    #[arg(long)]
    pub overwrite: bool,
}

/// `tactile features`
#[derive(Args, Debug)]
pub struct FeaturesArgs {
    /// Grasp dataset.
    #[arg(long)]
    pub dataset: PathBuf,
    /// Objects whose grasps to learn on (default: all in the dataset).
    #[arg(long, value_delimiter = ',')]
    pub object: Vec<String>,
    /// Codewords M.
    #[arg(long, default_value_t = 32)]
    pub atoms: usize,
    /// K-SVD iterations.
    #[arg(long, default_value_t = 10)]
    pub iterations: usize,
    /// Append the pooled force-torque and finger angles to the descriptor.
    #[arg(long)]
    pub with_state: bool,
    /// Output JSON.
    #[arg(long)]
    pub out: PathBuf,
}

/// `tactile train-predictor`
#[derive(Args, Debug)]
pub struct PredictorArgs {
    /// Grasp dataset.
    #[arg(long)]
    pub dataset: PathBuf,
    /// Objects to train on (one, or several for a shared predictor).
    #[arg(long, value_delimiter = ',')]
    pub object: Vec<String>,
    /// A dictionary from `tactile features` (default: learn one here).
    #[arg(long)]
    pub features: Option<PathBuf>,
    /// Append the pooled force-torque and finger angles (when learning the dictionary).
    #[arg(long)]
    pub with_state: bool,
    /// Cross-validation folds.
    #[arg(long, default_value_t = 5)]
    pub folds: usize,
    /// Principal components for the regrasp policies (5 individual, 20 general).
    #[arg(long, default_value_t = 5)]
    pub components: usize,
    /// What the regrasp policies read: `descriptor` (the thesis: PCA of the whole
    /// descriptor) or `state` (PCA of its standardised force-torque / finger-angle part;
    /// needs --with-state).
    #[arg(long, default_value = "descriptor")]
    pub policy_input: String,
    /// SVM penalty C.
    #[arg(long, default_value_t = 1.0)]
    pub c: f64,
    /// Weigh the classes' margin violations by their rarity.
    #[arg(long)]
    pub balanced: bool,
    /// Output folder (predictor.json, metrics.json).
    #[arg(long)]
    pub out: PathBuf,
}

/// `tactile train-regrasp`
#[derive(Args, Debug)]
pub struct RegraspArgs {
    /// predictor.json of the object.
    #[arg(long)]
    pub predictor: PathBuf,
    /// REPS updates.
    #[arg(long, default_value_t = 8)]
    pub updates: usize,
    /// Regrasps per update.
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Output folder (policy.json).
    #[arg(long)]
    pub out: PathBuf,
}

/// `tactile train-general`
#[derive(Args, Debug)]
pub struct GeneralArgs {
    /// Grasp dataset (its failed grasps are the transfer set's inputs).
    #[arg(long)]
    pub dataset: PathBuf,
    /// policy.json files of the individual policies.
    #[arg(long, value_delimiter = ',')]
    pub policies: Vec<PathBuf>,
    /// predictor.json shared by all objects (20 components).
    #[arg(long)]
    pub shared: PathBuf,
    /// Output folder (policy.json, metrics.json).
    #[arg(long)]
    pub out: PathBuf,
}

/// `tactile eval`
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// predictor.json judging the grasps (its components are the policy's inputs).
    #[arg(long)]
    pub predictor: PathBuf,
    /// policy.json (linear or general).
    #[arg(long)]
    pub policy: PathBuf,
    /// Object.
    #[arg(long)]
    pub object: String,
    /// Random grasps.
    #[arg(long, default_value_t = 100)]
    pub trials: usize,
    /// Regrasps per failed grasp at most.
    #[arg(long, default_value_t = 3)]
    pub regrasps: usize,
}

/// Runs a tactile subcommand.
pub fn run(g: Global, c: TactileCmd) -> Result<()> {
    match c {
        TactileCmd::Collect(a) => run_collect(g, a),
        TactileCmd::Features(a) => run_features(g, a),
        TactileCmd::TrainPredictor(a) => run_predictor(g, a),
        TactileCmd::TrainRegrasp(a) => tactile_policy::run_regrasp(g, a),
        TactileCmd::TrainGeneral(a) => tactile_policy::run_general(g, a),
        TactileCmd::Eval(a) => tactile_policy::run_eval(g, a),
    }
}

fn run_collect(g: Global, a: CollectArgs) -> Result<()> {
    if a.trials == 0 {
        bail!("--trials must be at least 1");
    }
    let spec = CollectSpec {
        objects: parse_objects(&a.objects)?,
        trials: a.trials,
        noise_scale: a.noise,
        seed: g.seed,
        threads: a.threads.max(1),
    };
    let scene = Scene::load(SCENE)?;
    let pb = bar((spec.objects.len() * a.trials) as u64, "grasps", g.quiet);
    let t0 = Instant::now();
    let trials = collect(&scene, &TrialConfig::default(), &spec, &|done, _| {
        pb.set_position(done as u64)
    })?;
    pb.finish_and_clear();
    let secs = t0.elapsed().as_secs_f64();
    let dir = write_trials(&a.out, &trials, a.overwrite)?;
    if !g.quiet {
        for o in &spec.objects {
            let n = trials.iter().filter(|t| t.object == *o).count();
            let held = trials.iter().filter(|t| t.object == *o && t.held).count();
            println!("{:>9}: {held}/{n} held after the shake", o.name());
        }
        println!(
            "{} trials in {secs:.1} s ({:.1} trials/s on {} threads) -> {}",
            trials.len(),
            trials.len() as f64 / secs.max(1e-9),
            spec.threads,
            dir.display()
        );
    }
    Ok(())
}

fn feature_cfg(atoms: usize, iterations: usize, with_state: bool) -> GraspFeatureConfig {
    GraspFeatureConfig {
        ksvd: KsvdConfig {
            atoms,
            iterations,
            ..KsvdConfig::default()
        },
        with_state,
        ..GraspFeatureConfig::default()
    }
}

fn run_features(g: Global, a: FeaturesArgs) -> Result<()> {
    let trials = read_trials(&a.dataset)?;
    let chosen = object_trials(&trials, &a.object)?;
    let seqs: Vec<&GraspSequence> = chosen.iter().map(|t| &t.sequence).collect();
    let mut cfg = feature_cfg(a.atoms, a.iterations, a.with_state);
    cfg.ksvd.seed = g.seed;
    let f = GraspFeatures::learn(&seqs, &cfg)?;
    save_json(&a.out, &f)?;
    if !g.quiet {
        let d = f.describe(seqs[0])?.len();
        println!(
            "dictionary of {} codewords on {} grasps: RMSE {:.4} -> {:.4}; descriptor {d} values -> {}",
            a.atoms,
            seqs.len(),
            f.rmse.first().copied().unwrap_or(f64::NAN),
            f.rmse.last().copied().unwrap_or(f64::NAN),
            a.out.display()
        );
    }
    Ok(())
}

fn run_predictor(g: Global, a: PredictorArgs) -> Result<()> {
    let source = InputSource::parse(&a.policy_input).with_context(|| {
        format!(
            "unknown --policy-input {:?} (descriptor, state)",
            a.policy_input
        )
    })?;
    let inputs = PolicyInputConfig {
        source,
        components: a.components,
    };
    let trials = read_trials(&a.dataset)?;
    let chosen = object_trials(&trials, &a.object)?;
    let seqs: Vec<&GraspSequence> = chosen.iter().map(|t| &t.sequence).collect();
    let held: Vec<bool> = chosen.iter().map(|t| t.held).collect();
    let features = match &a.features {
        Some(p) => load_json::<GraspFeatures>(p)?,
        None => GraspFeatures::learn(&seqs, &feature_cfg(32, 10, a.with_state))?,
    };
    let x = features.describe_all(&seqs)?;
    let svm = SvmConfig {
        seed: g.seed,
        c: a.c,
        balanced: a.balanced,
        ..SvmConfig::default()
    };
    let cv = cross_validate(&x, &held, a.folds, &svm)
        .with_context(|| format!("{}-fold cross-validation", a.folds))?;
    let name = a.object.join("+");
    let name = if name.is_empty() {
        "all".to_string()
    } else {
        name
    };
    let p = StabilityPredictor::with_features(&name, features, &x, &held, &svm, &inputs)?;
    save_json(&a.out.join("predictor.json"), &p)?;
    save_json(&a.out.join("metrics.json"), &cv)?;
    if !g.quiet {
        println!(
            "{name}: {}-fold CV accuracy {:.1} % on {} grasps ({:.1} % held) -> {}",
            a.folds,
            100.0 * cv.accuracy,
            seqs.len(),
            100.0 * cv.stable_fraction,
            a.out.display()
        );
    }
    Ok(())
}
