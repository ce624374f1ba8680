//! `closedloop visuomotor gps` and `visuomotor eval`. A run folder holds `state.json` (the
//! whole resumable run, rewritten atomically after every iteration), `metrics.jsonl` (one
//! line per iteration), `iter_<k>/` and `final/` (the visuomotor policy: safetensors under
//! PyTorch names + config.json, kind `visuomotor-policy`) and `training.png`.

use crate::Global;
use anyhow::{Context, Result, bail};
use clap::Args;
use closedloop_core::{Env, ResolvedCost};
use closedloop_data::{Checkpoint, RunDir, atomic};
use closedloop_nets::VisuomotorConfig;
use closedloop_repro::plot::{LinePlot, Series};
use closedloop_repro::{Budget, visuomotor_budget};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_visuomotor::{AfterInit, FrozenTrunk, GpsVisionRun, Timers, VisualEnv, demos};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Arguments of `visuomotor gps`.
#[derive(Args, Debug)]
pub struct GpsArgs {
    /// Scene (`arm7_door_v1`, `arm7_pickplace_v1`).
    #[arg(long)]
    pub scene: String,
    /// Demonstration dataset (`visuomotor demos`).
    #[arg(long)]
    pub demos: PathBuf,
    /// Pose-pre-trained trunk: a `train pose` checkpoint folder (its `final/`).
    #[arg(long, conflicts_with = "untrained_trunk")]
    pub trunk: Option<PathBuf>,
    /// Use a randomly initialised trunk instead (a baseline), with images of `--size`.
    #[arg(long)]
    pub untrained_trunk: bool,
    /// Image size WIDTHxHEIGHT; must match the trunk's (default: the trunk's, or 80x64).
    #[arg(long, value_parser = super::render::parse_size)]
    pub size: Option<(usize, usize)>,
    /// After the 2 initialisation iterations: global policy sampling or local sampling.
    #[arg(long, default_value = "global")]
    pub after_init: String,
    /// tiny (seconds), small (minutes), full (the thesis protocol).
    #[arg(long, default_value = "small")]
    pub budget: Budget,
    /// Run name (default: `vm-<scene>-<after-init>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Continue the run in the folder from its `state.json`.
    #[arg(long)]
    pub resume: bool,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
    /// Parallel environments (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Stop after this many iterations of this invocation (the run folder can be resumed).
    #[arg(long)]
    pub max_iterations: Option<usize>,
    /// Hidden widths of the policy head (default: the thesis' 40,40).
    #[arg(long, value_delimiter = ',')]
    pub head_hidden: Option<Vec<usize>>,
    /// Passes over the samples per head fit (default: the budget's).
    #[arg(long)]
    pub head_epochs: Option<usize>,
}

/// Arguments of `visuomotor eval`.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// Run folder of `visuomotor gps`.
    #[arg(long)]
    pub run: PathBuf,
    /// The trunk the run was trained with (the run stores the whole net; this only checks
    /// it and is optional).
    #[arg(long)]
    pub trunk: Option<PathBuf>,
    /// Test instances (default: the run's).
    #[arg(long)]
    pub instances: Option<usize>,
    /// Parallel environments (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

fn after_init(s: &str) -> Result<AfterInit> {
    match s {
        "global" => Ok(AfterInit::Global),
        "local" => Ok(AfterInit::Local),
        o => bail!("--after-init must be global or local, not '{o}'"),
    }
}

/// The trunk for `a`: loaded (checked against `--size`) or random.
fn trunk(a: &GpsArgs, state_dim: usize, du: usize, seed: u64) -> Result<FrozenTrunk> {
    match (&a.trunk, a.untrained_trunk) {
        (Some(dir), _) => {
            let mut cfg = FrozenTrunk::checkpoint_config(dir, state_dim, du)?;
            if let Some((w, h)) = a.size {
                cfg.width = w;
                cfg.height = h;
            }
            if let Some(hidden) = &a.head_hidden {
                cfg.hidden = hidden.clone();
            }
            Ok(FrozenTrunk::load(dir, &cfg)?)
        }
        (None, true) => {
            let (w, h) = a.size.unwrap_or((80, 64));
            let stages = (1..=5)
                .rev()
                .find(|&s| VisuomotorConfig::new(h, w, s).sizes().is_ok())
                .with_context(|| format!("{w}x{h} images are too small for the visuomotor net"))?;
            let mut cfg = VisuomotorConfig::new(h, w, stages)
                .with_state_dim(state_dim)
                .with_action_dim(du);
            if let Some(hidden) = &a.head_hidden {
                cfg.hidden = hidden.clone();
            }
            Ok(FrozenTrunk::random(&cfg, seed)?)
        }
        (None, false) => bail!("give --trunk <train pose checkpoint> or --untrained-trunk"),
    }
}

fn save_policy(
    run: &GpsVisionRun,
    dir: &Path,
    names: &[String],
    metrics: &serde_json::Value,
) -> Result<PathBuf> {
    let mut config = run.policy.checkpoint_config(names);
    config["scene"] = run.scene.clone().into();
    config["iteration"] = run.trainer.iteration.into();
    config["action_schedule"] = serde_json::to_value(&run.schedule)?;
    config["action_schedule_note"] = "these action dimensions ignore the net's output and \
                                      follow values[t] at control step t (the gripper)"
        .into();
    Ok(Checkpoint::save(
        dir,
        &run.policy.named_tensors()?,
        &config,
        metrics,
    )?)
}

/// Runs `visuomotor gps`.
pub fn gps(g: Global, a: GpsArgs) -> Result<()> {
    let scene = Scene::load(&a.scene)?;
    let mut base = MujocoEnv::new(&scene, &[])?;
    let du = base.spec().action.dim();
    let state_dim = closedloop_sim::task::robot_state_names().len();
    let mode = after_init(&a.after_init)?;
    let trunk = Arc::new(trunk(&a, state_dim, du, g.seed)?);
    let timers = Arc::new(Timers::default());
    let threads = a.threads.unwrap_or_else(rayon::current_num_threads);
    let mut config = visuomotor_budget::gps_config(&a.scene, a.budget, mode, g.seed);
    if let Some(e) = a.head_epochs {
        config.head.epochs = e;
    }
    let mut envs = VisualEnv::many(&scene, &config.camera, &trunk, &timers, threads)?;
    let names = envs[0].spec().observation.names.clone();
    let cost = ResolvedCost::resolve(&base.task().cost(), &names)?;
    let name = a
        .run
        .clone()
        .unwrap_or_else(|| format!("vm-{}-{}", a.scene, a.after_init));
    let dir = RunDir::new(&a.checkpoints, &name)?;
    let state_path = dir.path().join("state.json");
    let mut run = if a.resume && state_path.exists() {
        let mut r: GpsVisionRun = serde_json::from_slice(&std::fs::read(&state_path)?)
            .with_context(|| format!("reading {}", state_path.display()))?;
        r.trainer.after_load();
        if r.scene != scene.name {
            bail!(
                "{} is a run on {}, not {}",
                state_path.display(),
                r.scene,
                scene.name
            );
        }
        // The budget, --after-init, the seed and --head-epochs make the run's settings.
        super::run_state::check_same_json(
            &serde_json::to_value(&r.config)?,
            &serde_json::to_value(&config)?,
        )?;
        if r.policy.config().sizes()? != trunk.config().sizes()?
            || r.policy.inputs().points.len() != trunk.points()
        {
            bail!(
                "{} was trained with a trunk of another architecture",
                state_path.display()
            );
        }
        r
    } else {
        if a.resume {
            bail!("--resume: {} has no state.json", dir.path().display());
        }
        dir.check_replaceable(a.overwrite)?;
        // Everything that can be refused is checked before the folder is (re)made.
        let list = demos::read(&a.demos, &base)?;
        let run = GpsVisionRun::new(&scene, config, &trunk, &list, &envs[0])?;
        dir.recreate()?;
        run
    };
    let total = run.config.iterations();
    let pb = crate::progress::bar(total as u64, "iterations", g.quiet);
    pb.set_position(run.trainer.iteration as u64);
    let mut metrics = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(dir.path().join("metrics.jsonl"))?;
    let mut done_now = 0;
    while !run.done() {
        let rec = run.iterate(&mut envs, &mut base, &cost, &timers)?.clone();
        let line = serde_json::to_value(&rec)?;
        writeln!(metrics, "{line}")?;
        atomic::write_file(&state_path, &serde_json::to_vec(&run)?)?;
        save_policy(
            &run,
            &dir.path().join(format!("iter_{}", rec.iteration)),
            &names,
            &line,
        )?;
        let test = rec.test.as_ref().map_or(String::new(), |t| {
            format!(", test success {:.0} %", 100.0 * t.success_rate)
        });
        pb.set_message(format!(
            "{} cost {:.1}{test}",
            rec.phase, rec.stats.mean_cost
        ));
        pb.inc(1);
        if !g.quiet {
            let t = &rec.timing;
            pb.suspend(|| {
                eprintln!(
                    "iteration {} ({}): mean cost {:.2}{test}; {:.0} s ({} frames; sim {:.1} s, \
                     render {:.1} s, trunk {:.1} s summed over threads)",
                    rec.iteration,
                    rec.phase,
                    rec.stats.mean_cost,
                    rec.wall_s,
                    t.frames,
                    t.sim_s,
                    t.render_s,
                    t.net_s
                )
            });
        }
        done_now += 1;
        if a.max_iterations.is_some_and(|m| done_now >= m) && !run.done() {
            pb.finish_and_clear();
            if !g.quiet {
                println!(
                    "stopped after {done_now} iterations (--max-iterations); continue with --resume"
                );
            }
            return Ok(());
        }
    }
    pb.finish_and_clear();
    let last = serde_json::to_value(run.history.last())?;
    let fin = save_policy(&run, &dir.path().join("final"), &names, &last)?;
    plot(&run, &dir.path().join("training.png"))?;
    if !g.quiet {
        let t = run.history.iter().rev().find_map(|r| r.test.clone());
        println!(
            "final test success {} on {} instances; saved {}",
            t.as_ref()
                .map_or("n/a".into(), |t| format!("{:.1} %", 100.0 * t.success_rate)),
            run.config.test_instances,
            fin.display()
        );
    }
    Ok(())
}

fn plot(run: &GpsVisionRun, path: &Path) -> Result<()> {
    let (x, y): (Vec<f64>, Vec<f64>) = run
        .history
        .iter()
        .filter_map(|r| {
            r.test
                .as_ref()
                .map(|t| (r.iteration as f64 + 1.0, 100.0 * t.success_rate))
        })
        .unzip();
    LinePlot {
        title: format!("{}: test success of the visuomotor policy", run.scene),
        x_label: "iterations done".into(),
        y_label: "success (%)".into(),
        series: vec![Series {
            name: "test instances".into(),
            x,
            mean: y,
            std: None,
        }],
        log_x: false,
    }
    .render(path)?;
    Ok(())
}

/// Runs `visuomotor eval`.
pub fn eval(g: Global, a: EvalArgs) -> Result<()> {
    let state_path = a.run.join("state.json");
    let mut run: GpsVisionRun = serde_json::from_slice(
        &std::fs::read(&state_path).with_context(|| format!("reading {}", state_path.display()))?,
    )?;
    run.trainer.after_load();
    let scene = Scene::load(&run.scene)?;
    let cfg = run.policy.config().clone();
    let trunk = match &a.trunk {
        Some(dir) => FrozenTrunk::load(dir, &cfg)?,
        None => FrozenTrunk::from_tensors(&cfg, &run.policy.named_tensors()?)?,
    };
    if let Some(n) = a.instances {
        run.config.test_instances = n;
    }
    let timers = Arc::new(Timers::default());
    let threads = a.threads.unwrap_or_else(rayon::current_num_threads);
    let mut envs = VisualEnv::many(
        &scene,
        &run.config.camera,
        &Arc::new(trunk),
        &timers,
        threads,
    )?;
    let base = MujocoEnv::new(&scene, &[])?;
    let cost = ResolvedCost::resolve(&base.task().cost(), &envs[0].spec().observation.names)?;
    let t = run.test(&mut envs, &cost)?;
    if !g.quiet {
        println!(
            "{}: success {:.1} % on {} test instances (mean cost {:.2}) after {} iterations",
            run.scene,
            100.0 * t.success_rate,
            t.episodes,
            t.mean_cost,
            run.trainer.iteration
        );
    }
    Ok(())
}
