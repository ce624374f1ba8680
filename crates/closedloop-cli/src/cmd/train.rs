//! `closedloop train traj`: trajectory-centric RL on a MuJoCo task (closedloop-traj over
//! closedloop-sim). The run folder holds `state.json` (written atomically after every
//! iteration, so a killed run resumes with `--resume`), `history.jsonl`, and on completion
//! the `final/` checkpoint (local TVLG controllers and the global policy as safetensors).

use super::traj_args::{
    ActionsArg, InitArg, LqrBoundArg, MdgpsStepArg, PolicyWeightsArg, PriorArg, StepRuleArg,
    apply_overrides,
};
use super::traj_run::{PolicyState, RunState, save_final};
use crate::Global;
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand, ValueEnum};
use closedloop_core::ResolvedCost;
use closedloop_data::RunDir;
use closedloop_data::atomic::write_file;
use closedloop_repro::run::{build_conditions, default_variances, make_envs};
use closedloop_sim::Scene;
use closedloop_traj::policy::{GlobalPolicy, LinearPolicy};
use closedloop_traj::{Algo, Scheme, TrainConfig, Trainer};
use std::io::Write;
use std::path::PathBuf;

/// Training subcommands.
#[derive(Subcommand, Debug)]
pub enum TrainCmd {
    /// Trajectory-centric RL: LQR-FLM, PI2, PILQR, optionally under MDGPS (thesis ch. 2–3).
    Traj(TrajArgs),
    /// PPO with many parallel agents (Schulman et al. 2017; thesis Tables A.3–A.4 presets).
    Ppo(super::train_ppo::PpoArgs),
    /// TRPO (Schulman et al. 2015), the GAIL generator's optimiser of Sec. 6.4.
    Trpo(super::train_ppo::PpoArgs),
    /// Pose pre-training of the visuomotor trunk on a LeRobot image dataset (Sec. 2.4.4).
    Pose(super::train_pose::PoseArgs),
    /// A Time-Contrastive Network (ch. 5) on multi-view sequences, or a baseline objective.
    Tcn(super::tcn::TcnTrainArgs),
    /// One PPO expert for one skill of a multi-skill task (ch. 6 demonstrations).
    Expert(super::imitation::ExpertArgs),
    /// GAIL (Ho & Ermon 2016; thesis Eq. 6.2-6.3) on a `demos` dataset.
    Gail(super::imitation_gan::GanArgs),
    /// The intention GAN (Eq. 6.8-6.9): GAIL with a latent intention and its cost.
    IntentionGan(super::imitation_gan::GanArgs),
}

/// Local optimiser names on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum AlgoArg {
    /// LQR with fitted linear models.
    Lqr,
    /// Policy improvement with path integrals.
    Pi2,
    /// LQR-FLM then PI2 on the residuals.
    Pilqr,
}

/// Scheme names on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SchemeArg {
    /// Local controllers only.
    Local,
    /// MDGPS with local sampling.
    Mdgps,
    /// PI-GPS with global policy sampling.
    GlobalSampling,
    /// PI-GPS-W baseline.
    GlobalWeighted,
    /// REPS on the global policy's samples.
    GlobalReps,
}

/// How MDGPS linearises the global policy, on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum LinearizationArg {
    /// Its Jacobian at each step's mean sampled state.
    Jacobian,
    /// Regression of its outputs on the sampled states (the reference code's way).
    Regression,
}

/// Arguments of `train traj`.
#[derive(Args, Debug)]
pub struct TrajArgs {
    /// Local optimiser.
    #[arg(long, value_enum, default_value = "pilqr")]
    pub algo: AlgoArg,
    /// Task (scene name).
    #[arg(long, default_value = "reacher_v1")]
    pub task: String,
    /// Training conditions: a count of seeded reset draws, or `thesis` for the task's
    /// hand-placed ones (gripper pusher: Fig. A.1); `thesis:2` picks one of them.
    #[arg(long, default_value = "1")]
    pub conditions: String,
    /// Iterations to run (in total, counting those of a resumed run).
    #[arg(long, default_value_t = 10)]
    pub iterations: usize,
    /// Rollouts per condition per iteration.
    #[arg(long, default_value_t = 20)]
    pub samples: usize,
    /// Train a global policy with MDGPS (shorthand for `--scheme mdgps`).
    #[arg(long)]
    pub mdgps: bool,
    /// With --mdgps: sample the global policy on new random instances every iteration
    /// (shorthand for `--scheme global-sampling`, PI2 only).
    #[arg(long)]
    pub global_sampling: bool,
    /// Explicit scheme (overrides --mdgps/--global-sampling).
    #[arg(long, value_enum)]
    pub scheme: Option<SchemeArg>,
    /// Initial controller variance for every action (default: per action, (0.3 · half its
    /// range)², 1 if unbounded).
    #[arg(long)]
    pub init_variance: Option<f64>,
    /// Initial controllers: `zero` (K = 0, k = 0) or `lqr` (the reference's init_lqr PD
    /// around each condition's start; the default on `*_ref_v1` scenes).
    #[arg(long, value_enum)]
    pub init: Option<InitArg>,
    /// Dynamics prior: one per condition (the reference's layout, the default) or one
    /// shared by all conditions.
    #[arg(long, value_enum)]
    pub prior: Option<PriorArg>,
    /// Actions the rollouts record for learning: the controller's commands (default, as the
    /// reference) or the clipped actions the simulator applied.
    #[arg(long, value_enum)]
    pub actions: Option<ActionsArg>,
    /// PI2 KL bound per step (nats).
    #[arg(long)]
    pub pi2_kl: Option<f64>,
    /// LQR-FLM KL step per time step (nats).
    #[arg(long)]
    pub lqr_kl: Option<f64>,
    /// PILQR's step rule: `res-percent` (adapt the LQR step by the residual ratio, the
    /// default) or `const` (keep it; the reference door experiment's).
    #[arg(long, value_enum)]
    pub step_rule: Option<StepRuleArg>,
    /// Global policy family for the MDGPS schemes: `linear` or `mlp` (Burn, ReLU).
    #[arg(long, default_value = "linear")]
    pub policy: String,
    /// Hidden widths of the MLP global policy, e.g. `32,32` (default 64,64).
    #[arg(long, value_delimiter = ',')]
    pub policy_hidden: Option<Vec<usize>>,
    /// Passes over the samples per fit of the MLP global policy (default 20).
    #[arg(long)]
    pub policy_epochs: Option<usize>,
    /// LQR-FLM's KL bound: `trajectory` (one on the total, the reference's; the default)
    /// or `per-step`.
    #[arg(long, value_enum)]
    pub lqr_bound: Option<LqrBoundArg>,
    /// MDGPS-LQR-FLM's step rule: `shared` (one step size for all conditions, the
    /// reference's; the default) or `per-condition`.
    #[arg(long, value_enum)]
    pub mdgps_step: Option<MdgpsStepArg>,
    /// MDGPS: how the policy fit weights the local controllers' actions: `precision` (by
    /// C_t⁻¹, the reference's; the default) or `uniform`.
    #[arg(long, value_enum)]
    pub policy_weights: Option<PolicyWeightsArg>,
    /// MDGPS: sample the noisy global policy instead of the local controllers after its
    /// first fit (the reference's `sample_on_policy`).
    #[arg(long)]
    pub on_policy: bool,
    /// MDGPS: how the global policy is linearised for the local steps' KL bound.
    #[arg(long, value_enum, default_value = "regression")]
    pub policy_linearization: LinearizationArg,
    /// Forgetting factor of the linear global policy's recursive fit, in [0, 1) (default: 0.9
    /// with global policy sampling, 0 otherwise).
    #[arg(long)]
    pub policy_memory: Option<f64>,
    /// Episode length (default: the task's).
    #[arg(long)]
    pub horizon: Option<usize>,
    /// Simulation threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run name (default: `<algo>-<task>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Continue the run in the run folder from its last iteration.
    #[arg(long)]
    pub resume: bool,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
}

/// Runs a training subcommand.
pub fn run(g: Global, cmd: TrainCmd) -> Result<()> {
    match cmd {
        TrainCmd::Traj(a) => traj(g, a),
        TrainCmd::Ppo(a) => super::train_ppo::run(g, a, "ppo"),
        TrainCmd::Trpo(a) => super::train_ppo::run(g, a, "trpo"),
        TrainCmd::Pose(a) => super::train_pose::run(g, a),
        TrainCmd::Tcn(a) => super::tcn::train(g, a),
        TrainCmd::Expert(a) => super::imitation::expert(g, a),
        TrainCmd::Gail(a) => super::imitation_gan::train(g, a, false),
        TrainCmd::IntentionGan(a) => super::imitation_gan::train(g, a, true),
    }
}

fn scheme_of(a: &TrajArgs) -> Scheme {
    match a.scheme {
        Some(SchemeArg::Local) => Scheme::Local,
        Some(SchemeArg::Mdgps) => Scheme::Mdgps,
        Some(SchemeArg::GlobalSampling) => Scheme::GlobalSampling,
        Some(SchemeArg::GlobalWeighted) => Scheme::GlobalWeighted,
        Some(SchemeArg::GlobalReps) => Scheme::GlobalReps,
        None if a.global_sampling => Scheme::GlobalSampling,
        None if a.mdgps => Scheme::Mdgps,
        None => Scheme::Local,
    }
}

fn config_of(g: Global, a: &TrajArgs) -> TrainConfig {
    let mut c = TrainConfig {
        algo: match a.algo {
            AlgoArg::Lqr => Algo::Lqr,
            AlgoArg::Pi2 => Algo::Pi2,
            AlgoArg::Pilqr => Algo::Pilqr,
        },
        scheme: scheme_of(a),
        samples: a.samples,
        seed: g.seed,
        ..TrainConfig::default()
    };
    c.policy_linearization = match a.policy_linearization {
        LinearizationArg::Jacobian => closedloop_traj::Linearization::Jacobian,
        LinearizationArg::Regression => closedloop_traj::Linearization::Regression,
    };
    c
}

fn traj(g: Global, a: TrajArgs) -> Result<()> {
    let scene = Scene::load(&a.task)?;
    let threads = a.threads.unwrap_or_else(rayon::current_num_threads).max(1);
    let mut envs = make_envs(&scene, threads)?;
    let spec = closedloop_core::Env::spec(&envs[0]).clone();
    let cost = ResolvedCost::resolve(envs[0].cost_spec(), &spec.observation.names)
        .context("binding the task's cost to its observation")?;
    let run_name = a
        .run
        .clone()
        .unwrap_or_else(|| format!("{}-{}", format!("{:?}", a.algo).to_lowercase(), scene.name));
    let run = RunDir::new(&a.checkpoints, &run_name)?;
    let state_path = run.path().join("state.json");
    if a.resume && a.overwrite {
        bail!("--resume continues a run and --overwrite replaces it: pass one");
    }
    if a.resume && !state_path.exists() {
        bail!(
            "--resume: {} has no state.json to continue (no such run, or it was stopped \
             before its first iteration ended)",
            run.path().display()
        );
    }
    let mut state = if a.resume {
        let text = std::fs::read_to_string(&state_path)
            .with_context(|| format!("reading {}", state_path.display()))?;
        let mut s: RunState = serde_json::from_str(&text)
            .with_context(|| format!("parsing {}", state_path.display()))?;
        if s.task != scene.name {
            bail!("run {run_name} trains {}, not {}", s.task, scene.name);
        }
        let asked = config_of(g, &a);
        let have = &s.trainer.config;
        if (asked.algo, asked.scheme) != (have.algo, have.scheme) {
            bail!(
                "--resume: run {run_name} trains {:?} under {:?}, this command asks for {:?} \
                 under {:?}: a resume keeps the run's algorithm (pass its --algo/--scheme, or \
                 start a new run)",
                have.algo,
                have.scheme,
                asked.algo,
                asked.scheme
            );
        }
        s.trainer.after_load();
        super::history::truncate(&run.path().join("history.jsonl"), s.trainer.iteration)?;
        s
    } else {
        if run.path().exists() && !a.overwrite && !a.resume {
            bail!(
                "run folder {} exists: pass --resume to continue it or --overwrite to replace it",
                run.path().display()
            );
        }
        let mut config = config_of(g, &a);
        let reference = closedloop_repro::reference::apply_reference(&envs[0], &mut config)?;
        if reference && !g.quiet {
            eprintln!(
                "{}: the reference implementation's settings (docs/results/reference_audit.md)",
                scene.name
            );
        }
        apply_overrides(&mut config, &a, &envs)?;
        if a.init_variance.is_none() && !reference {
            config.init_variance_per_action = Some(default_variances(&spec));
        }
        let conditions = build_conditions(&mut envs[0], &a.conditions, g.seed)?;
        let horizon = a
            .horizon
            .unwrap_or(spec.max_episode_steps)
            .min(spec.max_episode_steps);
        let (dx, du) = (spec.observation.dim(), spec.action.dim());
        let policy = config
            .scheme
            .has_global_policy()
            .then(|| {
                if a.policy == "mlp" {
                    let mut cfg = closedloop_rl::global_policy::MlpGlobalConfig {
                        seed: g.seed,
                        ..Default::default()
                    };
                    if let Some(h) = &a.policy_hidden {
                        cfg.hidden = h.clone();
                    }
                    cfg.epochs = a.policy_epochs.unwrap_or(cfg.epochs);
                    let mut p =
                        closedloop_rl::global_policy::MlpGlobalPolicy::new(cfg, dx, du, 1.0);
                    p.set_covariance(config.initial_covariance(du)?);
                    return Ok(PolicyState::Mlp(p));
                }
                if a.policy != "linear" {
                    bail!("unknown --policy '{}': expected linear or mlp", a.policy);
                }
                let mut p = LinearPolicy::new(dx, du, 1.0);
                p.cov = config.initial_covariance(du)?;
                let default_memory = if config.scheme.samples_globally() {
                    0.9
                } else {
                    0.0
                };
                p.memory = a.policy_memory.unwrap_or(default_memory).clamp(0.0, 0.999);
                Ok::<_, anyhow::Error>(PolicyState::Linear(p))
            })
            .transpose()?;
        let x0 = closedloop_repro::run::initial_states(&mut envs[0], &conditions)?;
        let trainer = Trainer::with_initial_states(config, conditions, horizon, &x0, du)?;
        // Only now that the request is known to be valid is an old run replaced.
        run.recreate()?;
        RunState {
            task: scene.name.clone(),
            trainer,
            policy,
        }
    };
    let start = state.trainer.iteration;
    if start >= a.iterations && !g.quiet {
        eprintln!("run {run_name} already has {start} iterations");
    }
    let pb = crate::progress::bar(a.iterations as u64, "iterations", g.quiet);
    pb.set_position(start as u64);
    let mut history = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(run.path().join("history.jsonl"))?;
    while state.trainer.iteration < a.iterations {
        let policy: Option<&mut dyn GlobalPolicy> = state.policy.as_mut().map(PolicyState::as_dyn);
        let stats = state.trainer.iterate(&mut envs, &cost, policy)?;
        writeln!(history, "{}", serde_json::to_string(&stats)?)?;
        write_file(&state_path, serde_json::to_string(&state)?.as_bytes())?;
        pb.set_message(format!("cost {:.3}", stats.mean_cost));
        pb.inc(1);
        if !g.quiet {
            pb.suspend(|| {
                eprintln!(
                    "iter {:>3}  samples {:>6}  mean cost {:>10.4}{}",
                    stats.iteration,
                    stats.samples_total,
                    stats.mean_cost,
                    stats
                        .policy_loss
                        .map_or(String::new(), |l| format!("  policy mse {l:.3e}"))
                )
            });
        }
    }
    pb.finish_and_clear();
    let dir = save_final(&run, &state, &spec)?;
    if !g.quiet {
        println!("saved {}", dir.display());
    }
    Ok(())
}
