//! `closedloop gap diagnose`: where a nominal scene departs from a recorded "real"
//! dataset, which library effect explains it, how far the held-out gap shrinks with it.
//! Writes `report.json`, `report.md`, PNG plots and `corrected.json` (the effects as
//! overrides that `randomize --effects` and `gap patch` take) into `--out`.

use super::gap_report::{corrected, report};
use crate::Global;
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use closedloop_data::atomic::{AtomicDir, write_file};
use closedloop_sim::Scene;
use closedloop_sim2real::gap::{Commands, Corrected, DiagnoseConfig, RealData, diagnose};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

/// Gap subcommands.
#[derive(Subcommand, Debug)]
pub enum GapCmd {
    /// Diagnose the sim-to-real gap of a scene against a recorded LeRobot dataset.
    Diagnose(DiagnoseArgs),
    /// Write a scene with a corrected.json's model overrides applied, as MJCF.
    Patch {
        /// corrected.json from `gap diagnose`.
        #[arg(long)]
        effects: PathBuf,
        /// Where to write the patched MJCF.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Arguments of `gap diagnose`.
#[derive(Args, Debug)]
pub struct DiagnoseArgs {
    /// Nominal scene (name in scenes/ or MJCF path).
    #[arg(long)]
    pub scene: String,
    /// The recorded dataset (LeRobot v3.0; see the README's gap contract).
    #[arg(long)]
    pub real: PathBuf,
    /// `replay` (the recorded commands, open loop within each shooting segment) or a PPO
    /// checkpoint folder run closed loop on the predicted observations.
    #[arg(long, default_value = "replay")]
    pub policy: String,
    /// Share of the episodes held out for ranking.
    #[arg(long, default_value_t = 0.3)]
    pub holdout: f64,
    /// Shooting horizons to try (frames).
    #[arg(long, value_delimiter = ',', default_value = "5,10,20")]
    pub horizons: Vec<usize>,
    /// Most effects combined by forward selection.
    #[arg(long, default_value_t = 2)]
    pub max_effects: usize,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Report folder (written whole at the end: a run that fails or is killed leaves
    /// none).
    #[arg(long, default_value = "gap-report")]
    pub out: PathBuf,
    /// Replace an existing, non-empty report folder.
    #[arg(long)]
    pub overwrite: bool,
}

/// Runs a gap subcommand.
pub fn run(g: Global, c: GapCmd) -> Result<()> {
    match c {
        GapCmd::Diagnose(a) => run_diagnose(g, a),
        GapCmd::Patch { effects, out } => patch(g, &effects, &out),
    }
}

fn run_diagnose(g: Global, a: DiagnoseArgs) -> Result<()> {
    if !(a.holdout > 0.0 && a.holdout < 1.0) {
        bail!("--holdout must be in (0, 1), got {}", a.holdout);
    }
    let occupied = std::fs::read_dir(&a.out).is_ok_and(|mut d| d.next().is_some());
    if a.out.exists() && !a.out.is_dir() {
        bail!("--out {} exists and is not a folder", a.out.display());
    }
    if occupied && !a.overwrite {
        bail!(
            "--out {} exists and is not empty (pass --overwrite to replace it)",
            a.out.display()
        );
    }
    // Before the work, not after it: --overwrite replaces only a folder closedloop wrote.
    closedloop_data::atomic::check_replaceable(&a.out)?;
    let started = Instant::now();
    let scene = Scene::load(&a.scene)?;
    let min_horizon = a.horizons.iter().copied().min().unwrap_or(5).max(2);
    let data = RealData::open(&a.real, &scene, 2 * min_horizon)?;
    let cfg = DiagnoseConfig {
        holdout: a.holdout,
        horizons: a.horizons.clone(),
        max_effects: a.max_effects.max(1),
        seed: g.seed,
        ..DiagnoseConfig::default()
    };
    let threads = a.threads.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("thread pool")?;
    let quiet = g.quiet;
    let progress = move |s: &str| {
        if !quiet {
            eprintln!("[{:>5.1} s] {s}", started.elapsed().as_secs_f64());
        }
    };
    let policy = if a.policy == "replay" {
        None
    } else {
        Some(policy_fn(&PathBuf::from(&a.policy), &scene, &data)?)
    };
    let commands = match &policy {
        None => Commands::Replay,
        Some(p) => Commands::Policy(p.as_ref()),
    };
    let d = pool.install(|| diagnose(&scene, &data, commands, &cfg, &progress))?;
    let fixed = corrected(&a.scene, &d);
    let rep = report(&d, &a.scene)?;
    let dir = AtomicDir::create(&a.out, true)?;
    rep.write_as(dir.path(), "report.json")?;
    write_file(
        &dir.path().join("corrected.json"),
        serde_json::to_string_pretty(&fixed)?.as_bytes(),
    )?;
    dir.commit()?;
    if !g.quiet {
        println!("{}", d.verdict.summary);
        if let Some(top) = d.location.dims.first() {
            let force = d
                .location
                .joints
                .first()
                .map(|j| {
                    format!(
                        "; missing force mostly at joint {} ({:.0}%)",
                        j.name,
                        100.0 * j.share
                    )
                })
                .unwrap_or_default();
            println!(
                "gap mostly in {} ({:.0}% of the residual){force}; report in {}",
                top.name,
                100.0 * top.share,
                a.out.display()
            );
        }
    }
    Ok(())
}

/// A PPO checkpoint as a command source: its observation names must be dataset
/// observation names, its actions the scene's actuators (`ctrl:<name>`), in any order.
type PolicyFn = Box<dyn Fn(&[f64]) -> Vec<f64> + Sync>;

fn policy_fn(dir: &std::path::Path, scene: &Scene, data: &RealData) -> Result<PolicyFn> {
    let loaded = super::ppo_run::load(dir)?;
    let cfg = closedloop_data::Checkpoint::load_config(dir)?;
    let names = |k: &str| -> Vec<String> {
        cfg.get(k)
            .and_then(|v| v.as_array())
            .map(|a| {
                a.iter()
                    .filter_map(|s| s.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default()
    };
    let obs_names = names("observation");
    let inputs: Vec<usize> = obs_names
        .iter()
        .map(|n| {
            data.names.iter().position(|d| d == n).with_context(|| {
                format!("the policy observes '{n}', which the dataset does not record")
            })
        })
        .collect::<Result<_>>()?;
    let actuators =
        closedloop_sim::probe::names(&scene.model, closedloop_sim::probe::ObjKind::Actuator);
    let act_names = names("action");
    let outputs: Vec<usize> = actuators
        .iter()
        .map(|a| {
            act_names
                .iter()
                .position(|n| *n == format!("ctrl:{a}"))
                .with_context(|| {
                    format!(
                        "the policy does not command actuator '{a}' (its actions: {act_names:?})"
                    )
                })
        })
        .collect::<Result<_>>()?;
    let model = Mutex::new((loaded.model, loaded.normalizer));
    Ok(Box::new(move |obs: &[f64]| {
        let x: Vec<f64> = inputs.iter().map(|&k| obs[k]).collect();
        let guard = model.lock().unwrap_or_else(|e| e.into_inner());
        let u = closedloop_rl::eval::act(&guard.0, &guard.1, &x).unwrap_or_default();
        outputs
            .iter()
            .map(|&k| u.get(k).copied().unwrap_or(0.0))
            .collect()
    }))
}

/// A `corrected.json` written by `gap diagnose`.
fn read_corrected(path: &std::path::Path) -> Result<Corrected> {
    let text = std::fs::read_to_string(path).with_context(|| path.display().to_string())?;
    serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not a corrected.json from `gap diagnose`",
            path.display()
        )
    })
}

/// Its runtime effects as `effect:target=value, …`.
fn runtime_list(c: &Corrected) -> String {
    c.runtime
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// `scene` with a `corrected.json`'s model overrides baked in (training commands'
/// `--effects`); runtime effects (delays, deadzones, sensor bias) are named on stderr, as
/// the training envs do not simulate them.
pub fn with_effects(scene: Scene, effects: Option<&std::path::Path>, quiet: bool) -> Result<Scene> {
    let Some(path) = effects else {
        return Ok(scene);
    };
    let c = read_corrected(path)?;
    let patched = scene
        .with_overrides(&c.overrides)
        .with_context(|| format!("applying {} to scene {}", path.display(), scene.name))?;
    if !quiet {
        eprintln!(
            "effects from {}: {} model override(s){}",
            path.display(),
            c.overrides.len(),
            if c.runtime.is_empty() {
                String::new()
            } else {
                format!(
                    "; not simulated in training (runtime effects): {}",
                    runtime_list(&c)
                )
            }
        );
    }
    Ok(patched)
}

fn patch(g: Global, effects: &std::path::Path, out: &std::path::Path) -> Result<()> {
    let c = read_corrected(effects)?;
    let scene = Scene::load(&c.scene)?;
    let xml = scene.patched_xml(&c.overrides)?;
    write_file(out, xml.as_bytes())?;
    if !g.quiet {
        println!(
            "wrote {} ({} overrides{})",
            out.display(),
            c.overrides.len(),
            if c.runtime.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} runtime effect(s) not expressible in MJCF: {}",
                    c.runtime.len(),
                    runtime_list(&c)
                )
            }
        );
    }
    Ok(())
}
