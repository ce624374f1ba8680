//! `closedloop train gail|intention-gan` and `closedloop eval imitation` (thesis ch. 6).
//! Training reads a `demos` dataset (its state and action widths checked against the
//! task), runs the adversarial loop with a PPO or TRPO generator, logs Sec. 6.5's
//! diagnostics to `metrics.jsonl` every iteration, and saves the generator as a
//! policy-gradient checkpoint whose inputs are the task's observation and the intention,
//! with `imitation.json` beside it (task, latent, settings), and the discriminator in the
//! run's `discriminator` folder (which `--discriminator` starts a later run from).
//! `state/`, rewritten after every iteration, lets `--resume` continue a killed run
//! exactly ([`super::gan_resume`]).
//! Evaluation rolls the generator out with each intention of its latent's grid and reports
//! which target each reaches, the targets covered (by index and per test reset), the
//! mutual information and, for two intentions, the rule by which they share the targets.

use super::imitation::{SkillTaskArgs, TaskArg};
use super::ppo_run;
use crate::Global;
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use closedloop_core::Env;
use closedloop_data::RunDir;
use closedloop_data::atomic::write_file;
use closedloop_imitation::demo_io::read_demos;
use closedloop_imitation::discriminator_io::{load_discriminator, save_discriminator};
use closedloop_imitation::evaluate::per_intention;
use closedloop_imitation::gan::{GanConfig, GanRun};
use closedloop_imitation::intention::PredictorInputs;
use closedloop_imitation::latent::LatentSpec;
use closedloop_imitation::metrics::coverage;
use closedloop_imitation::reward::DiscriminatorTerm;
use closedloop_repro::imitation_split::split_rule;
use closedloop_rl::{OnPolicyConfig, Policy, TrpoConfig};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The generator's optimiser on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum GeneratorArg {
    /// PPO (γ 0.9, 8 × 250 steps per iteration).
    Ppo,
    /// TRPO (the thesis'; KL bound 0.01).
    Trpo,
}

/// The discriminator term of the generator's reward on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum TermArg {
    /// −log(1 − D) ≥ 0: a bonus every step, which favours surviving (the default).
    NegLogOneMinusD,
    /// log D ≤ 0: a penalty every step, so a generator that can end its episode (a walker
    /// that falls) gains by doing so.
    LogD,
}

/// The predictor's inputs on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PredictorInputsArg {
    /// p(i | s, a).
    StateAction,
    /// p(i | s).
    State,
}

/// Arguments of `train gail` and `train intention-gan`.
#[derive(Args, Debug)]
pub struct GanArgs {
    #[command(flatten)]
    pub task: SkillTaskArgs,
    /// Demonstration dataset written by `closedloop demos`.
    #[arg(long)]
    pub demos: PathBuf,
    /// The latent intention: `categorical:K` or `continuous[:D]` (intention-gan only).
    #[arg(long)]
    pub latent: Option<String>,
    /// Weight λ_I of the intention cost (intention-gan; 0: no intention cost).
    #[arg(long, default_value_t = 1.0)]
    pub lambda: f64,
    /// Generator iterations.
    #[arg(long, default_value_t = 300)]
    pub iterations: usize,
    /// The generator's optimiser.
    #[arg(long, value_enum, default_value = "ppo")]
    pub generator: GeneratorArg,
    /// Parallel agents.
    #[arg(long, default_value_t = 8)]
    pub agents: usize,
    /// Steps per agent per iteration (default: reacher 250, walker 256).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Initial standard deviation of the discriminator's instance noise (annealed to 0
    /// over half the iterations).
    #[arg(long, default_value_t = 0.5)]
    pub noise: f64,
    /// What the intention predictor conditions on: `state-action` (p(i | s, a), the
    /// thesis') or `state` (p(i | s): intentions told apart only by the states they visit).
    #[arg(long, value_enum, default_value = "state-action")]
    pub predictor_inputs: PredictorInputsArg,
    /// The discriminator term of the generator's reward.
    #[arg(long, value_enum, default_value = "neg-log-one-minus-d")]
    pub reward_term: TermArg,
    /// Start from this saved discriminator (a run's `discriminator` folder) instead of a
    /// fresh one: its network and input statistics, with a fresh Adam; it must judge the
    /// task's state and action widths.
    #[arg(long)]
    pub discriminator: Option<PathBuf>,
    /// Run name (default: `<gail|intention-gan>-<task><targets>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
    /// Continue the run from its last iteration (`state/`), with its settings and data.
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
}

fn gan_config(g: Global, a: &GanArgs, latent: Option<LatentSpec>) -> Result<GanConfig> {
    let base = a.task.ppo();
    let steps = a.steps.unwrap_or(base.steps_per_agent);
    let generator = match a.generator {
        GeneratorArg::Ppo => OnPolicyConfig::Ppo(closedloop_rl::PpoConfig {
            steps_per_agent: steps,
            seed: g.seed,
            ..base
        }),
        GeneratorArg::Trpo => OnPolicyConfig::Trpo(TrpoConfig {
            steps_per_agent: steps,
            gamma: base.gamma,
            seed: g.seed,
            ..TrpoConfig::default()
        }),
    };
    generator.validate()?;
    let mut c = GanConfig {
        iterations: a.iterations,
        latent,
        generator,
        ..GanConfig::default()
    };
    c.reward.lambda_intention = a.lambda;
    c.reward.term = match a.reward_term {
        TermArg::NegLogOneMinusD => DiscriminatorTerm::NegLogOneMinusD,
        TermArg::LogD => DiscriminatorTerm::LogD,
    };
    c.discriminator.noise.initial_std = a.noise;
    c.discriminator.noise.anneal_iterations = (a.iterations / 2).max(1);
    c.discriminator.fit.seed = g.seed;
    c.predictor.fit.seed = g.seed ^ 1;
    c.predictor.inputs = match a.predictor_inputs {
        PredictorInputsArg::StateAction => PredictorInputs::StateAction,
        PredictorInputsArg::State => PredictorInputs::State,
    };
    if [a.lambda, a.noise].iter().any(|v| v.is_nan() || *v < 0.0) {
        bail!("--lambda and --noise must be non-negative");
    }
    Ok(c)
}

/// Runs `train gail` (`intention` false) or `train intention-gan`.
pub fn train(g: Global, a: GanArgs, intention: bool) -> Result<()> {
    let latent = match (&a.latent, intention) {
        (Some(l), true) => Some(l.parse::<LatentSpec>()?),
        (None, true) => bail!("intention-gan needs --latent categorical:K or continuous[:D]"),
        (Some(_), false) => bail!("gail has no latent; use `train intention-gan --latent ...`"),
        (None, false) => None,
    };
    let algo = if intention { "intention-gan" } else { "gail" };
    let run = RunDir::new(
        &a.checkpoints,
        &a.run
            .clone()
            .unwrap_or_else(|| format!("{algo}-{}", a.task.name())),
    )?;
    let resumed = if a.resume {
        Some(super::gan_resume::load(&run)?)
    } else {
        run.check_replaceable(a.overwrite)?;
        None
    };
    // The global --seed defaults to 0: read as "not given" on resume.
    let g = match &resumed {
        Some((saved, _)) if g.seed == 0 => Global {
            seed: saved["seed"].as_u64().unwrap_or(0),
            ..g
        },
        _ => g,
    };
    let config = gan_config(g, &a, latent)?;
    let settings = serde_json::json!({
        "seed": g.seed, "algo": algo, "task": a.task.name(), "demos": a.demos,
        "agents": a.agents, "discriminator": a.discriminator, "gan": config,
    });
    if let Some((saved, _)) = &resumed {
        super::run_state::check_same_json(&saved["gan"], &settings["gan"])?;
        super::run_state::check_same_json(saved, &settings)?;
    }
    let tasks = a.task.build(None, a.agents)?;
    let spec = tasks[0].spec().clone();
    let (obs_dim, action_dim) = (spec.observation.dim(), spec.action.dim());
    let judge = a
        .discriminator
        .as_ref()
        .map(|dir| load_discriminator(dir, config.discriminator.clone(), obs_dim, action_dim))
        .transpose()?;
    let demos = read_demos(&a.demos, obs_dim, action_dim)
        .with_context(|| format!("demonstrations {} for {}", a.demos.display(), a.task.name()))?;
    let mut gan = match judge {
        Some(d) => GanRun::with_discriminator(tasks, &demos.pairs, &config, d)?,
        None => GanRun::new(tasks, &demos.pairs, &config)?,
    };
    let metrics_path = run.path().join("metrics.jsonl");
    let (mut metrics, start) = match &resumed {
        Some((_, snap)) => {
            gan.restore(snap)?;
            super::history::truncate(&metrics_path, snap.iteration)?;
            let f = std::fs::OpenOptions::new()
                .append(true)
                .open(&metrics_path)?;
            (f, snap.iteration)
        }
        None => {
            run.recreate()?;
            (std::fs::File::create(&metrics_path)?, 0)
        }
    };
    let pb = crate::progress::bar(a.iterations as u64, "iterations", g.quiet);
    pb.set_position(start as u64);
    for _ in start..a.iterations {
        let it = gan.iteration()?;
        writeln!(metrics, "{}", serde_json::to_string(&it)?)?;
        metrics.sync_data()?;
        super::gan_resume::save(&run, &settings, &gan.snapshot()?)?;
        let d = it.discriminator;
        pb.set_message(format!(
            "D {:.2}/{:.2}",
            d.expert_accuracy, d.generator_accuracy
        ));
        pb.inc(1);
        crate::progress::log(
            &pb,
            g.quiet,
            &format!(
                "iter {:>4}  return {:>8.3}  D acc expert {:.2} generator {:.2}  noise {:.3}{}",
                it.iteration,
                it.generator_return,
                d.expert_accuracy,
                d.generator_accuracy,
                d.noise_std,
                it.predictor_loss
                    .map_or(String::new(), |l| format!("  predictor NLL {l:.3}"))
            ),
        );
    }
    pb.finish_and_clear();
    let generator = gan.generator();
    let train = generator.config().settings_json();
    let latent = gan.latent();
    let dir = ppo_run::save(
        &run.checkpoint("final"),
        &a.task.name(),
        gan.generator_spec(),
        algo,
        &train,
        generator.named_tensors()?,
        generator.normalizer(),
        &serde_json::json!({ "iterations": a.iterations }),
    )?;
    let side = serde_json::json!({
        "task": a.task.task.as_str(),
        "targets": a.task.targets,
        "latent": latent.to_string(),
        "gan": config,
    });
    write_file(
        &dir.join("imitation.json"),
        serde_json::to_string_pretty(&side)?.as_bytes(),
    )?;
    let judge = save_discriminator(&run.checkpoint("discriminator"), gan.discriminator())?;
    if !g.quiet {
        println!(
            "saved {} (discriminator {})",
            dir.display(),
            judge.display()
        );
    }
    Ok(())
}

/// Arguments of `eval imitation`.
#[derive(Args, Debug)]
pub struct ImitationEvalArgs {
    /// Generator checkpoint written by `train gail|intention-gan` (…/final).
    #[arg(long)]
    pub checkpoint: PathBuf,
    /// Test resets per intention.
    #[arg(long, default_value_t = 20)]
    pub episodes: usize,
    /// Also write the rollouts' measures as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn side_file(dir: &Path) -> Result<(SkillTaskArgs, LatentSpec)> {
    let path = dir.join("imitation.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: not a generator checkpoint", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text)?;
    let task = SkillTaskArgs {
        task: {
            let name = v["task"].as_str().context("imitation.json: task")?;
            TaskArg::from_str(name, false)
                .map_err(|e| anyhow::anyhow!("imitation.json: task '{name}': {e}"))?
        },
        targets: v["targets"].as_u64().context("imitation.json: targets")? as usize,
    };
    let latent = v["latent"]
        .as_str()
        .context("imitation.json: latent")?
        .parse()?;
    Ok((task, latent))
}

/// Runs `eval imitation`.
pub fn eval(g: Global, a: ImitationEvalArgs) -> Result<()> {
    let (task, latent) = side_file(&a.checkpoint)?;
    let loaded = ppo_run::load(&a.checkpoint)?;
    let policy = Policy {
        model: loaded.model,
        normalizer: loaded.normalizer,
    };
    let mut env = task.build(None, 1)?.remove(0);
    let results = per_intention(&mut env, &policy, latent, a.episodes, g.seed ^ 0xE7A1)?;
    let cov = coverage(&results, task.skills());
    // The split rule reads reacher geometry (paths about the arm's base).
    let split = split_rule(&results).filter(|_| task.task == TaskArg::Reacher);
    if !g.quiet {
        let unit = if task.task == TaskArg::Reacher {
            "targets"
        } else {
            "skills"
        };
        println!(
            "{} with a {latent} latent, {} test resets per intention:",
            task.name(),
            a.episodes
        );
        for (r, (p, m)) in results.iter().zip(cov.achieved.iter().zip(&cov.majority)) {
            let shares: Vec<String> = p.iter().map(|v| format!("{:>4.0}%", 100.0 * v)).collect();
            let returns: Vec<String> = r.mean_returns().iter().map(|v| format!("{v:.1}")).collect();
            println!(
                "  intention {:?}: achieves skills / none {}  majority {}  mean return under each skill's reward {}",
                r.intention,
                shares.join(" "),
                m.map_or("-".into(), |j| j.to_string()),
                returns.join(" / ")
            );
        }
        println!(
            "{unit} covered {} of {} (per test reset, the intentions together achieve {:.0} % of the {unit}), mutual information {:.3} nats ({:.2} of ln {})",
            cov.covered,
            task.skills(),
            100.0 * cov.per_reset,
            cov.mutual_information,
            cov.normalised_mi,
            task.skills()
        );
        if let Some(r) = split.filter(|r| r.split_resets > 0) {
            println!(
                "the two intentions reach different targets on {} of {} resets; on those, intention 0's is the more counter-clockwise {:.0} % and the nearer {:.0} % of the time",
                r.split_resets,
                r.resets,
                100.0 * r.first_turns_ccw,
                100.0 * r.first_nearer
            );
        }
    }
    if let Some(path) = &a.json {
        let out = serde_json::json!({ "coverage": cov, "split": split, "rollouts": results });
        write_file(path, serde_json::to_string_pretty(&out)?.as_bytes())?;
    }
    Ok(())
}
