//! `closedloop train ppo|trpo`: PPO or TRPO (closedloop-rl) on a MuJoCo task with many
//! parallel agents.
//! The run folder holds `metrics.jsonl` (one line per iteration), `latest/` (a checkpoint
//! every `--save-every` iterations and whenever training stops, including on a non-finite
//! update, so the last good policy is kept), `final/` on completion and `training.png`
//! (mean episode return per iteration). `state/`, saved with `latest/`, lets `--resume`
//! continue a killed run exactly (see [`super::ppo_resume`]).

use super::ppo_run;
use crate::Global;
use anyhow::{Context, Result, bail};
use clap::Args;
use closedloop_data::RunDir;
use closedloop_repro::plot::{LinePlot, Series};
use closedloop_rl::eval::evaluate;
use closedloop_rl::{OnPolicy, OnPolicyConfig, PpoConfig, RlError, TrpoConfig};
use closedloop_sim::{MujocoEnv, Scene};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `train ppo` and `train trpo` (`--preset`, `--epochs`, `--lr`, `--entropy`,
/// `--target-kl` are PPO's; `--max-kl` is TRPO's).
#[derive(Args, Debug)]
pub struct PpoArgs {
    /// Task (scene name).
    #[arg(long, default_value = "point_mass_v1")]
    pub task: String,
    /// A `corrected.json` from `gap diagnose`: train on the scene with its effects.
    #[arg(long)]
    pub effects: Option<PathBuf>,
    /// Settings preset: `default`, `drawer` (thesis Table A.3) or `peg` (Table A.4).
    #[arg(long, default_value = "default")]
    pub preset: String,
    /// Iterations (each: every agent collects `--steps` steps, then the update; default:
    /// 500 on the reacher scenes, 50 elsewhere).
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Parallel agents (default: the preset's).
    #[arg(long)]
    pub agents: Option<usize>,
    /// Steps per agent per iteration (default: the preset's).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Optimisation epochs per iteration (default: the preset's).
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Minibatch size per agent (minibatch = agents × this; default: the preset's).
    #[arg(long)]
    pub minibatch_per_agent: Option<usize>,
    /// Adam step size (default: the preset's).
    #[arg(long)]
    pub lr: Option<f64>,
    /// Entropy bonus weight (default: the preset's).
    #[arg(long)]
    pub entropy: Option<f64>,
    /// Hidden widths of policy and value nets, e.g. `64,64` (default: the preset's).
    #[arg(long, value_delimiter = ',')]
    pub hidden: Option<Vec<usize>>,
    /// PPO's KL early stop: an epoch whose mean KL exceeds 1.5× this ends the update
    /// (default: the preset's; 0 turns the stop off, as cleanrl's default).
    #[arg(long)]
    pub target_kl: Option<f64>,
    /// TRPO's KL bound per step (default 0.01).
    #[arg(long)]
    pub max_kl: Option<f64>,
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
    /// Continue the run from its last save (`state/`), with its settings; `--iterations`
    /// is the total to reach.
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
}

/// The engine `algo` names with the settings the arguments give, starting from `base` (a
/// resumed run's settings) or the defaults.
fn engine_config(
    algo: &str,
    g: Global,
    a: &PpoArgs,
    base: Option<&OnPolicyConfig>,
) -> Result<OnPolicyConfig> {
    Ok(match algo {
        "trpo" => {
            if a.preset != "default"
                || a.epochs.is_some()
                || a.lr.is_some()
                || a.entropy.is_some()
                || a.target_kl.is_some()
            {
                bail!(
                    "--preset, --epochs, --lr, --entropy and --target-kl are PPO settings; TRPO takes --max-kl"
                );
            }
            let mut c = match base {
                Some(OnPolicyConfig::Trpo(c)) => c.clone(),
                _ => TrpoConfig {
                    seed: g.seed,
                    ..TrpoConfig::default()
                },
            };
            c.agents = a.agents.unwrap_or(c.agents);
            c.steps_per_agent = a.steps.unwrap_or(c.steps_per_agent);
            c.max_kl = a.max_kl.unwrap_or(c.max_kl);
            c.init_log_std = a.init_log_std.unwrap_or(c.init_log_std);
            if let Some(h) = &a.hidden {
                c.hidden = h.clone();
            }
            c.validate()?;
            OnPolicyConfig::Trpo(c)
        }
        _ => OnPolicyConfig::Ppo(config_of(g, a, base)?),
    })
}

fn config_of(g: Global, a: &PpoArgs, base: Option<&OnPolicyConfig>) -> Result<PpoConfig> {
    let mut c = match base {
        Some(OnPolicyConfig::Ppo(c)) if a.preset == "default" => c.clone(),
        _ => {
            let mut c = PpoConfig::preset(&a.preset).with_context(|| {
                format!(
                    "unknown preset '{}': expected default, drawer or peg",
                    a.preset
                )
            })?;
            c.seed = g.seed;
            c
        }
    };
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
    if let Some(v) = a.minibatch_per_agent {
        c.minibatch_per_agent = v;
    }
    if let Some(v) = a.entropy {
        c.entropy_coef = v;
    }
    if let Some(v) = a.init_log_std {
        c.init_log_std = v;
    }
    if let Some(v) = a.target_kl {
        c.target_kl = (v > 0.0).then_some(v);
    }
    if let Some(v) = &a.hidden {
        c.hidden = v.clone();
    }
    c.validate()?;
    Ok(c)
}

/// Runs `train ppo` (`algo` = "ppo") or `train trpo` ("trpo").
pub fn run(g: Global, a: PpoArgs, algo: &str) -> Result<()> {
    let scene = super::gap::with_effects(Scene::load(&a.task)?, a.effects.as_deref(), g.quiet)?;
    let run_name = a
        .run
        .clone()
        .unwrap_or_else(|| format!("{algo}-{}", scene.name));
    let run = RunDir::new(&a.checkpoints, &run_name)?;
    let resumed = if a.resume {
        Some(super::ppo_resume::load(&run)?)
    } else {
        run.check_replaceable(a.overwrite)?;
        None
    };
    let probe = MujocoEnv::new(&scene, &[])?;
    let spec = closedloop_core::Env::spec(&probe).clone();
    let config = match &resumed {
        None => engine_config(algo, g, &a, None)?,
        Some((saved, _)) => {
            let saved_algo = match saved.config {
                OnPolicyConfig::Ppo(_) => "ppo",
                OnPolicyConfig::Trpo(_) => "trpo",
            };
            if saved_algo != algo || saved.task != scene.name || saved.effects != a.effects {
                bail!(
                    "--resume: {} is a {saved_algo} run on '{}' (effects {:?}); this command is \
                     {algo} on '{}' (effects {:?})",
                    run.path().display(),
                    saved.task,
                    saved.effects,
                    scene.name,
                    a.effects
                );
            }
            let mut c = engine_config(algo, g, &a, Some(&saved.config))?;
            // The global --seed defaults to 0: read as "not given" here.
            if g.seed == 0 {
                match (&mut c, &saved.config) {
                    (OnPolicyConfig::Ppo(c), OnPolicyConfig::Ppo(s)) => c.seed = s.seed,
                    (OnPolicyConfig::Trpo(c), OnPolicyConfig::Trpo(s)) => c.seed = s.seed,
                    _ => {}
                }
            }
            super::ppo_resume::check_same(&saved.config, &c)?;
            c
        }
    };
    let mut learner = OnPolicy::new(
        &config,
        spec.observation.dim(),
        spec.action.dim(),
        closedloop_nets::Backend::Flex,
    )?;
    let mut envs: Vec<MujocoEnv> = (0..config.agents())
        .map(|_| MujocoEnv::new(&scene, &[]))
        .collect::<Result<_, _>>()?;
    let metrics_path = run.path().join("metrics.jsonl");
    let (mut xs, mut returns) = (Vec::new(), Vec::new());
    let start = match &resumed {
        None => {
            run.recreate()?;
            std::fs::File::create(&metrics_path)?;
            0
        }
        Some((saved, snap)) => {
            super::ppo_resume::restore(saved, snap, &mut learner, &mut envs)?;
            let done = saved.learner.iteration;
            for (i, line) in super::history::truncate(&metrics_path, done)?
                .iter()
                .enumerate()
            {
                if let Some(r) = line["mean_return"].as_f64().filter(|r| r.is_finite()) {
                    xs.push(i as f64);
                    returns.push(r);
                }
            }
            if !g.quiet {
                eprintln!("resuming {} at iteration {done}", run.path().display());
            }
            done
        }
    };
    let mut metrics = std::fs::OpenOptions::new()
        .append(true)
        .open(&metrics_path)?;
    let train_json = config.settings_json();
    let save = |l: &OnPolicy, name: &str, m: &serde_json::Value| -> Result<PathBuf> {
        ppo_run::save(
            &run.path().join(name),
            &scene.name,
            &spec,
            algo,
            &train_json,
            l.named_tensors()?,
            l.normalizer(),
            m,
        )
    };
    let iterations = a
        .iterations
        .unwrap_or_else(|| default_iterations(&scene.name));
    let pb = crate::progress::bar(iterations as u64, "iterations", g.quiet);
    pb.set_position(start as u64);
    let mut last = serde_json::Value::Null;
    for i in start..iterations {
        let stats = match learner.iteration(&mut envs) {
            Ok(s) => s,
            Err(e @ RlError::NonFinite { .. }) => {
                let dir = save(&learner, "latest", &last)?;
                bail!("{e}; last good checkpoint: {}", dir.display());
            }
            Err(e) => return Err(e.into()),
        };
        last = stats.detail.clone();
        writeln!(metrics, "{}", serde_json::to_string(&stats.detail)?)?;
        if stats.mean_return.is_finite() {
            xs.push(i as f64);
            returns.push(stats.mean_return);
        }
        pb.set_message(format!("ret {:.2}", stats.mean_return));
        pb.inc(1);
        if !g.quiet {
            pb.suspend(|| {
                eprintln!(
                    "iter {:>4}  steps {:>8}  return {:>10.3}  kl {:.4}",
                    i, stats.env_steps, stats.mean_return, stats.kl
                )
            });
        }
        if a.save_every > 0 && (i + 1) % a.save_every == 0 {
            save(&learner, "latest", &last)?;
            super::ppo_resume::save(&run, &learner, &envs, &scene.name, a.effects.as_deref())?;
        }
    }
    pb.finish_and_clear();
    // Before the evaluation resets the agents' environments: a later `--resume` with more
    // --iterations continues the training episodes where they were.
    super::ppo_resume::save(&run, &learner, &envs, &scene.name, a.effects.as_deref())?;
    let mut final_metrics = serde_json::json!({ "last_iteration": last });
    if a.eval_episodes > 0 {
        let policy = learner.policy();
        let cost = super::eval::task_cost(&envs[0])?;
        let eps = evaluate(
            &policy.model,
            &policy.normalizer,
            &mut envs,
            a.eval_episodes,
            g.seed ^ 0xE7A1,
            cost.as_ref(),
        )?;
        let summary = closedloop_rl::eval::EvalSummary::of(&eps);
        let (mean, success) = (summary.mean_return, summary.success_rate);
        final_metrics["eval_mean_return"] = mean.into();
        final_metrics["eval_success_rate"] = success.into();
        final_metrics["eval_mean_final_distance"] = summary.mean_final_distance.into();
        if !g.quiet {
            let distance = summary
                .mean_final_distance
                .map(|d| format!(", final distance {d:.4}"))
                .unwrap_or_default();
            println!(
                "deterministic evaluation: {} episodes, mean return {mean:.3}{distance}, success {:.1}%",
                eps.len(),
                100.0 * success
            );
        }
    }
    save(&learner, "latest", &final_metrics)?;
    let dir = save(&learner, "final", &final_metrics)?;
    if !xs.is_empty() {
        LinePlot {
            title: format!("{} on {}", algo.to_uppercase(), scene.name),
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

/// Iterations when `--iterations` is not given: the reachers need about 500 of the default
/// batches (8 agents × 256 steps; `reacher_v1`, 300 test episodes: TRPO 0.007 m, PPO
/// 0.026 m after 500, 0.131 / 0.130 m after 50), the other tasks' quick runs 50.
fn default_iterations(scene: &str) -> usize {
    if scene.starts_with("reacher") {
        500
    } else {
        50
    }
}
