//! `closedloop experiment <name> --budget tiny|small|full`: a thesis reproduction
//! (closedloop-repro), written as report.md + results.json + PNG plots into `--out`.
//!
//! The report folder is built under a temporary sibling and moved into place when the
//! experiment has finished, so a killed or failed run leaves the previous report (or
//! nothing) behind; an existing report is replaced only with `--overwrite`, and only when
//! closedloop wrote it (its `.closedloop` marker).

use crate::Global;
use anyhow::Result;
use clap::Args;
use closedloop_data::atomic::AtomicDir;
use closedloop_repro::tcn_imitation::PouringOptions;
use closedloop_repro::{Budget, EXPERIMENTS, SceneChoice, run_experiment};
use closedloop_tcn::domain::RewardNorm;
use std::path::PathBuf;

/// Arguments of `experiment`.
#[derive(Args, Debug)]
pub struct ExperimentArgs {
    /// Experiment name (`list` prints them).
    pub name: String,
    /// Compute budget: tiny (CI, seconds), small (minutes), full (the thesis protocol).
    #[arg(long, default_value = "tiny")]
    pub budget: Budget,
    /// Report folder (default: docs/results/<name>, or docs/results/<name>-ref with
    /// `--scene ref`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Simulation threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Trained TCNs (`<DIR>/<method>/best_loss`, as `tcn-tables` exports them) for
    /// fig5.6-pouring to load instead of training its own.
    #[arg(long)]
    pub checkpoints: Option<PathBuf>,
    /// How fig5.6-pouring's TCN rewards normalise frames: running (training's batch-norm
    /// averages), domain (the video's and the robot camera's own statistics) or frame
    /// (each frame's own; the default).
    #[arg(long, value_parser = parse_norm)]
    pub reward_norm: Option<RewardNorm>,
    /// Scene: `project` (ours, the default) or `ref` (rebuilt from the author's reference
    /// model, run with its settings; fig3.3-gripper).
    #[arg(long, default_value = "project", value_parser = parse_scene)]
    pub scene: SceneChoice,
    /// Replace an existing report folder (one closedloop wrote).
    #[arg(long)]
    pub overwrite: bool,
}

fn parse_scene(s: &str) -> Result<SceneChoice, String> {
    match s {
        "project" => Ok(SceneChoice::Project),
        "ref" => Ok(SceneChoice::Reference),
        _ => Err(format!("'{s}': expected project or ref")),
    }
}

fn parse_norm(s: &str) -> Result<RewardNorm, String> {
    RewardNorm::parse(s).map_err(|e| e.to_string())
}

/// Runs `experiment`.
pub fn run(g: Global, a: ExperimentArgs) -> Result<()> {
    if a.name == "list" {
        for (n, d) in EXPERIMENTS {
            println!("{n:<20} {d}");
        }
        return Ok(());
    }
    let out = a.out.clone().unwrap_or_else(|| {
        let suffix = if a.scene == SceneChoice::Reference {
            "-ref"
        } else {
            ""
        };
        PathBuf::from("docs/results").join(format!("{}{suffix}", a.name))
    });
    if !EXPERIMENTS.iter().any(|(n, _)| *n == a.name) {
        let known: Vec<&str> = EXPERIMENTS.iter().map(|(n, _)| *n).collect();
        anyhow::bail!(
            "unknown experiment '{}'; known: {}",
            a.name,
            known.join(", ")
        );
    }
    let non_empty = std::fs::read_dir(&out).is_ok_and(|mut d| d.next().is_some());
    if non_empty && !a.overwrite {
        anyhow::bail!(
            "{} already holds a report (pass --overwrite to replace it)",
            out.display()
        );
    }
    let dir = AtomicDir::create(&out, true)?;
    let threads = a.threads.unwrap_or_else(rayon::current_num_threads);
    let start = std::time::Instant::now();
    let progress = |msg: &str| {
        if !g.quiet {
            eprintln!("[{:>6.1} s] {msg}", start.elapsed().as_secs_f64());
        }
    };
    let report = run_experiment(
        &a.name,
        a.budget,
        g.seed,
        threads,
        dir.path(),
        &PouringOptions {
            checkpoints: a.checkpoints.clone(),
            reward_norm: a.reward_norm,
        },
        a.scene,
        &progress,
    )?;
    let files = report.write(dir.path())?;
    let written = dir.commit()?;
    if !g.quiet {
        for f in files {
            let name = f.file_name().unwrap_or_default();
            println!("wrote {}", written.join(name).display());
        }
    }
    Ok(())
}
