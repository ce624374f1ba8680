//! `closedloop simopt`: the SimOpt loop (closedloop-sim2real, thesis Alg. 3) on a task
//! against a held-out reality — a scene with hidden overrides (`--reality drawer_v1
//! --reality-override body.pos:cabinet=0.15,0.85,0`) or a LeRobot dataset folder.
//!
//! The run folder holds `iterations.jsonl` (one record per SimOpt iteration: the
//! distribution trained on, PPO's last statistics, real success/return, every REPS update
//! with its distribution), `distribution-<i>.json` (p_{i+1}), `policy-<i>/` (the PPO
//! checkpoint trained on p_i), `real-<i>.json` (the real episodes' observations and
//! actions), `sim-<i>.json` (the policy simulated at p_{i+1}'s mean from the same starts),
//! `summary.json`, `distribution.png` (each parameter's mean ± std per update) and
//! `discrepancy.png` (mean sample discrepancy per update). `--resume` continues a killed
//! run after its last complete iteration (its distribution, policy and `state-<i>.json`,
//! the policy's exact normaliser): every iteration's seeds derive from the seed and the
//! iteration's index, so the resumed run ends as the uninterrupted one.

use super::ppo_run;
use super::simopt_io::{
    Outputs, default_std, initial_distribution, load_params, parse_observed, ppo_config,
};
use crate::Global;
use anyhow::{Context, Result, bail};
use clap::Args;
use closedloop_data::RunDir;
use closedloop_sim::{MujocoEnv, Override, Scene};
use closedloop_sim2real::{
    DatasetReality, Event, ParamSpace, Reality, RolloutMode, SceneReality, SimOpt, SimOptConfig,
};
use std::path::PathBuf;

/// Arguments of `simopt`.
#[derive(Args, Debug)]
pub struct SimOptArgs {
    /// Task (scene name or MJCF path) trained and randomised.
    #[arg(long, default_value = "drawer_v1")]
    pub task: String,
    /// A `corrected.json` from `gap diagnose`: start SimOpt from the scene with its effects.
    #[arg(long)]
    pub effects: Option<PathBuf>,
    /// The reality: a scene (name or path; with `--reality-override`) or a LeRobot dataset
    /// folder.
    #[arg(long)]
    pub reality: String,
    /// Hidden overrides of a scene reality, e.g. `body.pos:cabinet=0.15,0.85,0` (repeatable).
    #[arg(long = "reality-override")]
    pub reality_overrides: Vec<String>,
    /// Parameter space: `cabinet-x`, `robot-and-cabinet` (drawer_v1 presets),
    /// `robot-and-rope` (swing_peg_v1) or a JSON file with a list of parameter specs.
    #[arg(long, default_value = "cabinet-x")]
    pub params: String,
    /// Initial mean per parameter (default: the task scene's nominal values).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub init_mean: Option<Vec<f64>>,
    /// Initial standard deviation per parameter (one value: the same for all; default: the
    /// preset's — robot-and-rope has its own — else 0.02).
    #[arg(long, value_delimiter = ',')]
    pub init_std: Option<Vec<f64>>,
    /// Observed dimensions and weights of the discrepancy, `name=w,...` (default: the
    /// task's set — drawer_v1: Table A.3's joint angles 0.5, handle position 1.0;
    /// swing_peg_v1: Table A.4's joint angles 0.05, peg position and motion 1.0).
    #[arg(long, value_delimiter = ',')]
    pub observe: Option<Vec<String>>,
    /// Leave the handle's x out of the discrepancy (Sec. 7.4.5).
    #[arg(long)]
    pub hide_handle_x: bool,
    /// `closed-loop` (the policy in simulation) or `open-loop` (replay the real actions).
    #[arg(long, default_value = "closed-loop")]
    pub mode: String,
    /// SimOpt iterations.
    #[arg(long, default_value_t = 3)]
    pub iterations: usize,
    /// PPO iterations in the first SimOpt iteration.
    #[arg(long, default_value_t = 100)]
    pub rl_first: usize,
    /// PPO iterations after a warm start.
    #[arg(long, default_value_t = 20)]
    pub rl_warm: usize,
    /// Real rollouts per iteration.
    #[arg(long, default_value_t = 3)]
    pub real_episodes: usize,
    /// REPS updates per iteration.
    #[arg(long, default_value_t = 20)]
    pub updates: usize,
    /// Parameter samples per update.
    #[arg(long, default_value_t = 200)]
    pub samples: usize,
    /// PPO agents (default 32).
    #[arg(long, default_value_t = 32)]
    pub agents: usize,
    /// PPO steps per agent per iteration (default: one episode).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Run name (default `simopt-<task>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
    /// Continue the run after its last complete iteration, with its settings;
    /// `--iterations` is the total to reach.
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
}

/// Where a resumed run stands: its outputs, reopened, and the iterations already done.
fn resume(
    run: &RunDir,
    space: &ParamSpace,
    config: &serde_json::Value,
    opt: &mut SimOpt,
) -> Result<(Outputs, usize)> {
    let saved_path = run.path().join("config.json");
    if !run.path().is_dir() {
        bail!(
            "--resume: there is no run folder {} to resume",
            run.path().display()
        );
    }
    let text = std::fs::read_to_string(&saved_path)
        .with_context(|| format!("--resume: {} is not a SimOpt run", run.path().display()))?;
    let mut saved: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{}", saved_path.display()))?;
    // The number of iterations is the total to reach, so it may change.
    saved["simopt"]["iterations"] = config["simopt"]["iterations"].clone();
    super::run_state::check_same_json(&saved["simopt"], &config["simopt"])?;
    super::run_state::check_same_json(&saved, config)?;
    let (out, records) = Outputs::resume(run.path(), space)?;
    let done = records.len();
    if done == 0 {
        bail!(
            "--resume: {} has no complete iteration to continue from; start it again with \
             --overwrite",
            run.path().display()
        );
    }
    let last = done - 1;
    let file = |name: String| run.path().join(name);
    let dist: closedloop_sim2real::ParamDistribution = serde_json::from_str(
        &std::fs::read_to_string(file(format!("distribution-{last}.json")))
            .context("the last iteration's distribution")?,
    )?;
    let policy = ppo_run::load(&file(format!("policy-{last}")))?;
    let normalizer: closedloop_rl::ObsNormalizer = serde_json::from_str(
        &std::fs::read_to_string(file(format!("state-{last}.json")))
            .context("the last iteration's normaliser (state-<i>.json)")?,
    )?;
    opt.resume_at(
        done,
        dist,
        closedloop_sim2real::MeanPolicy {
            model: policy.model,
            normalizer,
        },
    )?;
    Ok((out, done))
}

fn reality(a: &SimOptArgs, task: &Scene) -> Result<Box<dyn Reality>> {
    let path = PathBuf::from(&a.reality);
    if path.join("meta").join("info.json").is_file() {
        if !a.reality_overrides.is_empty() {
            bail!("--reality-override applies to a scene reality, not to a dataset");
        }
        return Ok(Box::new(DatasetReality::open(&path, task)?));
    }
    let scene = Scene::load(&a.reality).with_context(|| {
        format!(
            "--reality {}: neither a LeRobot dataset nor a scene",
            a.reality
        )
    })?;
    let hidden: Vec<Override> = a
        .reality_overrides
        .iter()
        .map(|s| s.parse())
        .collect::<Result<_, _>>()?;
    Ok(Box::new(SceneReality::new(scene, hidden)?))
}

/// Runs `simopt`.
pub fn run(g: Global, a: SimOptArgs) -> Result<()> {
    let scene = super::gap::with_effects(Scene::load(&a.task)?, a.effects.as_deref(), g.quiet)?;
    let run = RunDir::new(
        &a.checkpoints,
        a.run
            .as_deref()
            .unwrap_or(&format!("simopt-{}", scene.name)),
    )?;
    if !a.resume {
        run.check_replaceable(a.overwrite)?;
    }
    let space = ParamSpace::new(load_params(&a.params)?, &scene)?;
    let init = initial_distribution(
        &space,
        a.init_mean.as_deref(),
        &a.init_std.clone().unwrap_or_else(|| default_std(&a.params)),
        ("--init-mean", "--init-std"),
    )?;
    let mode = match a.mode.as_str() {
        "closed-loop" => RolloutMode::ClosedLoop,
        "open-loop" => RolloutMode::OpenLoop,
        m => bail!("--mode {m}: expected closed-loop or open-loop"),
    };
    let observed = parse_observed(a.observe.as_deref(), &scene.name, a.hide_handle_x)?;
    let probe = MujocoEnv::new(&scene, &[])?;
    let spec = closedloop_core::Env::spec(&probe).clone();
    let ppo = ppo_config(&scene.name, &spec, a.agents, a.steps, g.seed);
    let cfg = SimOptConfig {
        iterations: a.iterations,
        rl_iterations_first: a.rl_first,
        rl_iterations_warm: a.rl_warm,
        real_episodes: a.real_episodes,
        updates_per_iteration: a.updates,
        samples_per_update: a.samples,
        observed,
        mode,
        ppo,
        seed: g.seed,
        ..SimOptConfig::default()
    };
    let mut reality = reality(&a, &scene)?;
    let mut opt = SimOpt::new(cfg.clone(), scene.clone(), space.clone(), Vec::new(), init)?;
    let config = serde_json::json!({
        "task": scene.name, "reality": reality.describe(), "params": space.specs, "simopt": cfg,
    });
    let (mut out, start) = if a.resume {
        resume(&run, &space, &config, &mut opt)?
    } else {
        run.recreate()?;
        let out = Outputs::new(run.path(), &space)?;
        out.write_json("config.json", &config)?;
        (out, 0)
    };
    if start >= a.iterations && a.resume && !g.quiet {
        eprintln!("all {} iterations were done already", a.iterations);
    }
    for i in start..a.iterations {
        if !g.quiet {
            eprintln!("SimOpt iteration {i}: {}", out.describe(opt.distribution()));
        }
        let pb = crate::progress::bar(1, "ppo", g.quiet);
        let mut on_event = |e: Event<'_>| match e {
            Event::Rl {
                index,
                total,
                stats,
            } => {
                pb.set_length(total as u64);
                pb.set_position(index as u64 + 1);
                pb.set_message(format!("ppo {:.2}", stats.mean_return));
            }
            Event::Update {
                index,
                total,
                record,
            } => {
                pb.set_length(total as u64);
                pb.set_position(index as u64 + 1);
                pb.set_message(format!("D {:.3}", record.mean_cost));
            }
        };
        let record = opt.iteration(reality.as_mut(), &mut on_event)?;
        pb.finish_and_clear();
        if let Some(p) = opt.policy() {
            let named = closedloop_nets::named_tensors(&p.model)?;
            ppo_run::save(
                &run.path().join(format!("policy-{i}")),
                &scene.name,
                &spec,
                "ppo",
                &serde_json::to_value(&cfg.ppo)?,
                named,
                &p.normalizer,
                &serde_json::json!({ "simopt_iteration": i, "real_success": record.real_success }),
            )?;
            // The checkpoint stores the normaliser in f32; a resume needs it exactly.
            out.write_json(&format!("state-{i}.json"), &p.normalizer)?;
        }
        out.record(&record)?;
        if !g.quiet {
            eprintln!(
                "  sim return {:.2} (success {:.0}%), real success {}, D {:.3} → {:.3}",
                record.sim_return,
                100.0 * record.sim_success,
                record
                    .real_success
                    .map_or("unknown".into(), |s| format!("{:.0}%", 100.0 * s)),
                record.updates.first().map_or(f64::NAN, |u| u.mean_cost),
                record.updates.last().map_or(f64::NAN, |u| u.mean_cost),
            );
        }
    }
    out.finish(opt.distribution())?;
    if !g.quiet {
        println!("final: {}", out.describe(opt.distribution()));
        println!("saved {}", run.path().display());
    }
    Ok(())
}
