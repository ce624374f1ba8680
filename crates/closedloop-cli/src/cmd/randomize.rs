//! `closedloop randomize`: plain domain randomisation (thesis Sec. 7.3.1, Fig. 7.4 left) —
//! PPO on the task with the chosen parameters drawn from N(mean, std²) at every episode, no
//! distribution updates. Writes `metrics.jsonl` (one line per PPO iteration), `final/` (the
//! checkpoint), `training.png` (mean return per iteration) and `eval.json`: deterministic
//! episodes on the nominal scene and on the randomised one.

use super::ppo_run;
use super::simopt_io::{default_std, initial_distribution, load_params, ppo_config};
use crate::Global;
use anyhow::Result;
use clap::Args;
use closedloop_data::RunDir;
use closedloop_data::atomic::write_file;
use closedloop_repro::plot::{LinePlot, Series};
use closedloop_rl::eval::{EvalSummary, evaluate};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_sim2real::{ParamSpace, Randomization, RandomizedEnv, train_randomized};
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

/// Arguments of `randomize`.
#[derive(Args, Debug)]
pub struct RandomizeArgs {
    /// Task (scene name or MJCF path).
    #[arg(long, default_value = "drawer_v1")]
    pub task: String,
    /// A `corrected.json` from `gap diagnose`: randomise around the scene with its effects.
    #[arg(long)]
    pub effects: Option<PathBuf>,
    /// Parameter space: `cabinet-x`, `robot-and-cabinet`, `robot-and-rope` or a JSON file
    /// of parameter specs.
    #[arg(long, default_value = "cabinet-x")]
    pub params: String,
    /// Mean per parameter (default: the scene's nominal values).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub mean: Option<Vec<f64>>,
    /// Standard deviation per parameter (one value: the same for all; default: the
    /// preset's — robot-and-rope has its own — else 0.02).
    #[arg(long, value_delimiter = ',')]
    pub std: Option<Vec<f64>>,
    /// PPO iterations.
    #[arg(long, default_value_t = 100)]
    pub iterations: usize,
    /// PPO agents.
    #[arg(long, default_value_t = 32)]
    pub agents: usize,
    /// Steps per agent per iteration (default: one episode).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Deterministic evaluation episodes on each of the nominal and randomised scenes.
    #[arg(long, default_value_t = 16)]
    pub eval_episodes: usize,
    /// Run name (default `randomize-<task>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
}

/// Runs `randomize`.
pub fn run(g: Global, a: RandomizeArgs) -> Result<()> {
    let scene = super::gap::with_effects(Scene::load(&a.task)?, a.effects.as_deref(), g.quiet)?;
    let run = RunDir::new(
        &a.checkpoints,
        a.run
            .as_deref()
            .unwrap_or(&format!("randomize-{}", scene.name)),
    )?;
    run.check_replaceable(a.overwrite)?;
    let space = ParamSpace::new(load_params(&a.params)?, &scene)?;
    let std = a.std.clone().unwrap_or_else(|| default_std(&a.params));
    let distribution = initial_distribution(&space, a.mean.as_deref(), &std, ("--mean", "--std"))?;
    let probe = MujocoEnv::new(&scene, &[])?;
    let spec = closedloop_core::Env::spec(&probe).clone();
    let cfg = ppo_config(&scene.name, &spec, a.agents, a.steps, g.seed);
    let source = Arc::new(Randomization {
        scene: scene.clone(),
        space,
        distribution,
        fixed: Vec::new(),
    });
    run.recreate()?;
    let mut metrics = std::fs::File::create(run.path().join("metrics.jsonl"))?;
    let pb = crate::progress::bar(a.iterations as u64, "iterations", g.quiet);
    let mut io_err = None;
    let trained = train_randomized(
        Arc::clone(&source),
        cfg.clone(),
        None,
        a.iterations,
        &mut |i, s| {
            if let Err(e) = serde_json::to_string(s)
                .map_err(anyhow::Error::from)
                .and_then(|l| Ok(writeln!(metrics, "{l}")?))
            {
                io_err.get_or_insert(e);
            }
            pb.set_message(format!("ret {:.2}", s.mean_return));
            pb.inc(1);
            if !g.quiet {
                pb.suspend(|| {
                    eprintln!(
                        "iter {i:>4}  steps {:>8}  return {:>9.3}  success {:.2}",
                        s.env_steps, s.mean_return, s.success_rate
                    )
                });
            }
        },
    )?;
    pb.finish_and_clear();
    if let Some(e) = io_err {
        return Err(e);
    }
    let policy = &trained.policy;
    let mut nominal: Vec<MujocoEnv> = (0..2)
        .map(|_| MujocoEnv::new(&scene, &[]))
        .collect::<Result<_, _>>()?;
    let mut randomized: Vec<RandomizedEnv> = (0..2)
        .map(|_| RandomizedEnv::new(Arc::clone(&source)))
        .collect::<Result<_, _>>()?;
    let seed = g.seed ^ 0xE7A1;
    let eval = serde_json::json!({
        "nominal": EvalSummary::of(&evaluate(&policy.model, &policy.normalizer, &mut nominal, a.eval_episodes, seed, None)?),
        "randomized": EvalSummary::of(&evaluate(&policy.model, &policy.normalizer, &mut randomized, a.eval_episodes, seed, None)?),
        "redraws": trained.redraws,
        "diverged": trained.diverged,
        "distribution": source.distribution,
        "parameters": source.space.names(),
    });
    write_file(
        &run.path().join("eval.json"),
        serde_json::to_string_pretty(&eval)?.as_bytes(),
    )?;
    let dir = ppo_run::save(
        &run.path().join("final"),
        &scene.name,
        &spec,
        "ppo",
        &serde_json::to_value(&cfg)?,
        closedloop_nets::named_tensors(&policy.model)?,
        &policy.normalizer,
        &eval,
    )?;
    let pts: Vec<(f64, f64)> = trained
        .stats
        .iter()
        .enumerate()
        .filter(|(_, s)| s.mean_return.is_finite())
        .map(|(i, s)| (i as f64, s.mean_return))
        .collect();
    if !pts.is_empty() {
        LinePlot {
            title: format!("PPO with domain randomisation on {}", scene.name),
            x_label: "iteration".into(),
            y_label: "mean episode return".into(),
            series: vec![Series {
                name: "training episodes".into(),
                x: pts.iter().map(|p| p.0).collect(),
                mean: pts.iter().map(|p| p.1).collect(),
                std: None,
            }],
            log_x: false,
        }
        .render(&run.path().join("training.png"))?;
    }
    if !g.quiet {
        println!("nominal scene: {}", eval["nominal"]);
        println!("randomised scene: {}", eval["randomized"]);
        println!("saved {}", dir.display());
    }
    Ok(())
}
