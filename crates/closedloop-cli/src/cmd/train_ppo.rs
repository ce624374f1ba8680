//! `closedloop train ppo`: PPO (closedloop-rl) on a MuJoCo task with many parallel agents.
//! The run folder holds `metrics.jsonl` (one line per iteration), `latest/` (a checkpoint
//! every `--save-every` iterations and whenever training stops, including on a non-finite
//! update, so the last good policy is kept), `final/` on completion and `training.png`
//! (mean episode return per iteration).

use super::ppo_run;
use crate::Global;
use anyhow::{Context, Result, bail};
use clap::Args;
use closedloop_data::RunDir;
use closedloop_repro::plot::{LinePlot, Series};
use closedloop_rl::eval::evaluate;
use closedloop_rl::{Ppo, PpoConfig, RlError};
use closedloop_sim::{MujocoEnv, Scene};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `train ppo`.
#[derive(Args, Debug)]
pub struct PpoArgs {
    /// Task (scene name).
    #[arg(long, default_value = "point_mass_v1")]
    pub task: String,
    /// Settings preset: `default`, `drawer` (thesis Table A.3) or `peg` (Table A.4).
    #[arg(long, default_value = "default")]
    pub preset: String,
    /// Iterations (each: every agent collects `--steps` steps, then the update).
    #[arg(long, default_value_t = 50)]
    pub iterations: usize,
    /// Parallel agents (default: the preset's).
    #[arg(long)]
    pub agents: Option<usize>,
    /// Steps per agent per iteration (default: the preset's).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Optimisation epochs per iteration (default: the preset's).
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Adam step size (default: the preset's).
    #[arg(long)]
    pub lr: Option<f64>,
    /// Entropy bonus weight (default: the preset's).
    #[arg(long)]
    pub entropy: Option<f64>,
    /// Hidden widths of policy and value nets, e.g. `64,64` (default: the preset's).
    #[arg(long, value_delimiter = ',')]
    pub hidden: Option<Vec<usize>>,
    /// Initial log standard deviation of the policy (default: the preset's).
    #[arg(long, allow_hyphen_values = true)]
    pub init_log_std: Option<f64>,
    /// Save `latest/` every this many iterations.
    #[arg(long, default_value_t = 10)]
    pub save_every: usize,
    /// Deterministic evaluation episodes at the end (0: none).
    #[arg(long, default_value_t = 16)]
    pub eval_episodes: usize,
    /// Run name (default: `ppo-<task>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
}

fn config_of(g: Global, a: &PpoArgs) -> Result<PpoConfig> {
    let mut c = PpoConfig::preset(&a.preset).with_context(|| {
        format!(
            "unknown preset '{}': expected default, drawer or peg",
            a.preset
        )
    })?;
    c.seed = g.seed;
    if let Some(v) = a.agents {
        c.agents = v;
    }
    if let Some(v) = a.steps {
        c.steps_per_agent = v;
    }
    if let Some(v) = a.epochs {
        c.epochs = v;
    }
    if let Some(v) = a.lr {
        c.learning_rate = v;
    }
    if let Some(v) = a.entropy {
        c.entropy_coef = v;
    }
    if let Some(v) = a.init_log_std {
        c.init_log_std = v;
    }
    if let Some(v) = &a.hidden {
        c.hidden = v.clone();
    }
    c.validate()?;
    Ok(c)
}

/// Runs `train ppo`.
pub fn run(g: Global, a: PpoArgs) -> Result<()> {
    let scene = Scene::load(&a.task)?;
    let config = config_of(g, &a)?;
    let run_name = a
        .run
        .clone()
        .unwrap_or_else(|| format!("ppo-{}", scene.name));
    let run = RunDir::new(&a.checkpoints, &run_name)?;
    if run.path().exists() && !a.overwrite {
        bail!(
            "run folder {} exists: pass --overwrite to replace it",
            run.path().display()
        );
    }
    let mut envs: Vec<MujocoEnv> = (0..config.agents)
        .map(|_| MujocoEnv::new(&scene, &[]))
        .collect::<Result<_, _>>()?;
    let spec = closedloop_core::Env::spec(&envs[0]).clone();
    let mut ppo = Ppo::new(
        config.clone(),
        spec.observation.dim(),
        spec.action.dim(),
        closedloop_nets::Backend::Flex,
    )?;
    if run.path().exists() {
        std::fs::remove_dir_all(run.path())?;
    }
    std::fs::create_dir_all(run.path())?;
    let mut metrics = std::fs::File::create(run.path().join("metrics.jsonl"))?;
    let save = |ppo: &Ppo, name: &str, m: &serde_json::Value| -> Result<PathBuf> {
        ppo_run::save(
            &run.path().join(name),
            &scene.name,
            &spec,
            ppo.config(),
            ppo.named_tensors()?,
            ppo.normalizer(),
            m,
        )
    };
    let pb = crate::progress::bar(a.iterations as u64, "iterations", g.quiet);
    let (mut xs, mut returns) = (Vec::new(), Vec::new());
    let mut last = serde_json::Value::Null;
    for i in 0..a.iterations {
        let stats = match ppo.iteration(&mut envs) {
            Ok(s) => s,
            Err(e @ RlError::NonFinite { .. }) => {
                let dir = save(&ppo, "latest", &last)?;
                bail!("{e}; last good checkpoint: {}", dir.display());
            }
            Err(e) => return Err(e.into()),
        };
        last = serde_json::to_value(&stats)?;
        writeln!(metrics, "{}", serde_json::to_string(&stats)?)?;
        if stats.mean_return.is_finite() {
            xs.push(i as f64);
            returns.push(stats.mean_return);
        }
        pb.set_message(format!("ret {:.2}", stats.mean_return));
        pb.inc(1);
        if !g.quiet {
            pb.suspend(|| {
                eprintln!(
                    "iter {:>4}  steps {:>8}  return {:>10.3}  kl {:.4}  entropy {:.3}  epochs {}",
                    stats.iteration,
                    stats.env_steps,
                    stats.mean_return,
                    stats.update.approx_kl,
                    stats.update.entropy,
                    stats.update.epochs
                )
            });
        }
        if a.save_every > 0 && (i + 1) % a.save_every == 0 {
            save(&ppo, "latest", &last)?;
        }
    }
    pb.finish_and_clear();
    let mut final_metrics = serde_json::json!({ "last_iteration": last });
    if a.eval_episodes > 0 {
        let eps = evaluate(
            &ppo.model(),
            ppo.normalizer(),
            &mut envs,
            a.eval_episodes,
            g.seed ^ 0xE7A1,
        )?;
        let mean = eps.iter().map(|e| e.episode_return).sum::<f64>() / eps.len() as f64;
        let success = eps.iter().filter(|e| e.success).count() as f64 / eps.len() as f64;
        final_metrics["eval_mean_return"] = mean.into();
        final_metrics["eval_success_rate"] = success.into();
        if !g.quiet {
            println!(
                "deterministic evaluation: {} episodes, mean return {mean:.3}, success {:.1}%",
                eps.len(),
                100.0 * success
            );
        }
    }
    save(&ppo, "latest", &final_metrics)?;
    let dir = save(&ppo, "final", &final_metrics)?;
    if !xs.is_empty() {
        LinePlot {
            title: format!("PPO on {}", scene.name),
            x_label: "iteration".into(),
            y_label: "mean episode return".into(),
            series: vec![Series {
                name: "training episodes".into(),
                x: xs,
                mean: returns,
                std: None,
            }],
            log_x: false,
        }
        .render(&run.path().join("training.png"))?;
    }
    if !g.quiet {
        println!("saved {}", dir.display());
    }
    Ok(())
}
