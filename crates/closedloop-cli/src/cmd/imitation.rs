//! `closedloop train expert` and `closedloop demos` (thesis ch. 6): one PPO expert per
//! skill of a multi-skill task, saved as a policy-gradient checkpoint, and the experts'
//! rollouts pooled, shuffled and written as one unlabelled LeRobot demonstration dataset
//! (the skill in a `demo.skill` column that only evaluation reads). The multi-skill tasks
//! are named by `--task`: `reacher` (with `--targets`; skill j reaches target j),
//! `walker` (Walker-2D; skills 0 run forward, 1 run backward, 2 jump) and `gripper`
//! (gripper-pusher; skills 0 grasp, 1 push when grasped, each from its own start).

use super::ppo_run;
use crate::Global;
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use closedloop_core::Env;
use closedloop_data::RunDir;
use closedloop_imitation::ImitationError;
use closedloop_imitation::demo_io::write_demos;
use closedloop_imitation::demos::Demonstrations;
use closedloop_imitation::expert::{
    ExpertTraining, locomotion_ppo, manipulation_ppo, short_horizon_ppo, train_expert,
};
use closedloop_imitation::tasks::{
    GRASP_PUSH_SKILLS, GraspPush, GraspPushConfig, ImitationTask, MultiReacher, MultiReacherConfig,
    SkillTask, WALKER_SKILLS, Walker, WalkerConfig,
};
use closedloop_rl::{OnPolicyConfig, Policy, PpoConfig};
use closedloop_sim::Scene;
use std::path::PathBuf;

/// The multi-skill tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TaskArg {
    /// reacher_v1 with `--targets` targets; skill j reaches target j.
    Reacher,
    /// walker2d_v1; skills 0 run forward, 1 run backward, 2 jump.
    Walker,
    /// gripper_pusher_v1; skills 0 grasp, 1 push when grasped.
    Gripper,
}

impl TaskArg {
    /// The name on the command line and in `imitation.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            TaskArg::Reacher => "reacher",
            TaskArg::Walker => "walker",
            TaskArg::Gripper => "gripper",
        }
    }
}

/// The multi-skill task.
#[derive(Args, Debug, Clone)]
pub struct SkillTaskArgs {
    /// Task: `reacher` (with `--targets`), `walker` or `gripper`.
    #[arg(long, value_enum, default_value = "reacher")]
    pub task: TaskArg,
    /// Number of targets (reacher only).
    #[arg(long, default_value_t = 2)]
    pub targets: usize,
}

impl SkillTaskArgs {
    /// `n` copies of the task, rewarding `skill` (None: no reward). The gripper-pusher's
    /// episodes start from the skill's start (without a skill: either, half each).
    pub fn build(&self, skill: Option<usize>, n: usize) -> Result<Vec<ImitationTask>> {
        match self.task {
            TaskArg::Reacher => {
                let scene = Scene::load("reacher_v1")?;
                let config = MultiReacherConfig {
                    targets: self.targets,
                    skill,
                    ..MultiReacherConfig::default()
                };
                (0..n)
                    .map(|_| {
                        Ok(ImitationTask::Reacher(MultiReacher::new(
                            &scene,
                            config.clone(),
                        )?))
                    })
                    .collect()
            }
            TaskArg::Walker => {
                let scene = Scene::load("walker2d_v1")?;
                let config = WalkerConfig {
                    skill,
                    ..WalkerConfig::default()
                };
                (0..n)
                    .map(|_| Ok(ImitationTask::Walker(Walker::new(&scene, config.clone())?)))
                    .collect()
            }
            TaskArg::Gripper => {
                let scene = Scene::load("gripper_pusher_v1")?;
                let config = GraspPushConfig {
                    skill,
                    start: skill,
                    ..GraspPushConfig::default()
                };
                (0..n)
                    .map(|_| {
                        Ok(ImitationTask::GraspPush(GraspPush::new(
                            &scene,
                            config.clone(),
                        )?))
                    })
                    .collect()
            }
        }
    }

    /// The task's name in checkpoints and datasets.
    pub fn name(&self) -> String {
        match self.task {
            TaskArg::Walker => "walker2d".into(),
            TaskArg::Gripper => "gripper_pusher".into(),
            TaskArg::Reacher => format!("reacher{}", self.targets),
        }
    }

    /// The skills' names (the reacher's are its target indices: none here).
    fn skill_names(&self) -> &'static [&'static str] {
        match self.task {
            TaskArg::Walker => &WALKER_SKILLS,
            TaskArg::Gripper => &GRASP_PUSH_SKILLS,
            TaskArg::Reacher => &[],
        }
    }

    /// Number of skills.
    pub fn skills(&self) -> usize {
        match self.task {
            TaskArg::Reacher => self.targets,
            _ => self.skill_names().len(),
        }
    }

    /// The PPO settings of the task's experts and generators (the reacher's short
    /// horizon, the walker's locomotion, the gripper's manipulation).
    pub fn ppo(&self) -> PpoConfig {
        match self.task {
            TaskArg::Walker => locomotion_ppo(),
            TaskArg::Gripper => manipulation_ppo(),
            TaskArg::Reacher => short_horizon_ppo(),
        }
    }

    /// How the task's experts are trained by default.
    pub fn expert_training(&self) -> ExpertTraining {
        match self.task {
            TaskArg::Walker => ExpertTraining::locomotion(),
            TaskArg::Gripper => ExpertTraining::manipulation(),
            TaskArg::Reacher => ExpertTraining::default(),
        }
    }

    /// What skill `j` is, for messages.
    pub fn skill_name(&self, j: usize) -> String {
        match self.task {
            TaskArg::Reacher => format!("target {j}"),
            _ => self
                .skill_names()
                .get(j)
                .map_or(format!("skill {j}"), |s| s.to_string()),
        }
    }
}

/// Arguments of `train expert`.
#[derive(Args, Debug)]
pub struct ExpertArgs {
    #[command(flatten)]
    pub task: SkillTaskArgs,
    /// The skill the expert learns (reacher: the target's index; walker: 0 run forward,
    /// 1 run backward, 2 jump).
    #[arg(long)]
    pub skill: usize,
    /// PPO iterations.
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Parallel agents.
    #[arg(long, default_value_t = 8)]
    pub agents: usize,
    /// Steps per agent per iteration.
    #[arg(long)]
    pub steps: Option<usize>,
    /// Run name (default: `expert-<task><targets>-<skill>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
}

/// Runs `train expert`.
pub fn expert(g: Global, a: ExpertArgs) -> Result<()> {
    let tasks = a.task.build(Some(a.skill), a.agents)?;
    let spec = tasks[0].spec().clone();
    let run = RunDir::new(
        &a.checkpoints,
        &a.run
            .clone()
            .unwrap_or_else(|| format!("expert-{}-{}", a.task.name(), a.skill)),
    )?;
    run.check_replaceable(a.overwrite)?;
    let mut training = a.task.expert_training();
    if let OnPolicyConfig::Ppo(c) = &mut training.optimiser {
        c.seed = g.seed;
        c.steps_per_agent = a.steps.unwrap_or(c.steps_per_agent);
        c.validate()?;
    }
    training.iterations = a.iterations.unwrap_or(training.iterations);
    let pb = crate::progress::bar(training.iterations as u64, "expert", g.quiet);
    let (policy, log) = train_expert(tasks, &training, &mut |s| {
        pb.set_message(format!("ret {:.2}", s.mean_return));
        pb.inc(1);
    })?;
    pb.finish_and_clear();
    run.recreate()?;
    let mut env = a.task.build(Some(a.skill), 1)?.remove(0);
    let summary = evaluate_expert(&mut env, &policy, a.skill, 20, g.seed ^ 0xE7A1)?;
    let train = training.optimiser.settings_json();
    let metrics = serde_json::json!({
        "skill": a.skill,
        "iterations": log.len(),
        "last_mean_return": log.last().map(|l| l.mean_return),
        "eval_mean_return": summary.0,
        "eval_reached": summary.1,
    });
    let dir = ppo_run::save(
        &run.checkpoint("final"),
        &a.task.name(),
        &spec,
        "ppo",
        &train,
        policy_tensors(&policy)?,
        &policy.normalizer,
        &metrics,
    )?;
    if !g.quiet {
        println!(
            "expert for {}: mean return {:.3}, achieves it in {:.0}% of 20 test resets",
            a.task.skill_name(a.skill),
            summary.0,
            100.0 * summary.1
        );
        println!("saved {}", dir.display());
    }
    Ok(())
}

fn policy_tensors(p: &Policy) -> Result<closedloop_nets::NamedTensors> {
    Ok(closedloop_nets::named_tensors(&p.model)?)
}

/// The expert's mean return under its skill's reward, and the share of episodes that
/// achieved the skill, on `episodes` resets from `seed`.
pub fn evaluate_expert(
    env: &mut ImitationTask,
    policy: &Policy,
    skill: usize,
    episodes: usize,
    seed: u64,
) -> Result<(f64, f64)> {
    let mut act = |x: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(policy.act(x)?) };
    let r = closedloop_imitation::evaluate::roll_out(env, &mut act, episodes, seed)?;
    Ok(closedloop_imitation::evaluate::skill_score(&r, skill))
}

/// Arguments of `demos`.
#[derive(Args, Debug)]
pub struct DemosArgs {
    #[command(flatten)]
    pub task: SkillTaskArgs,
    /// The experts' checkpoint folders, in skill order (`train expert` writes
    /// checkpoints/expert-<task><targets>-<skill>/final).
    #[arg(long, value_delimiter = ',', required = true)]
    pub experts: Vec<PathBuf>,
    /// Episodes per expert.
    #[arg(long, default_value_t = 20)]
    pub episodes: usize,
    /// Gaussian noise on the experts' actions, as a multiple of each expert's own
    /// exploration standard deviation (1: samples of the stochastic expert, as GAIL
    /// assumes; 0: its mean actions).
    #[arg(long, default_value_t = 1.0)]
    pub noise_scale: f64,
    /// Dataset folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing dataset.
    #[arg(long)]
    pub overwrite: bool,
}

/// Runs `demos`.
pub fn demos(g: Global, a: DemosArgs) -> Result<()> {
    let env = a.task.build(None, 1)?.remove(0);
    let spec = env.spec().clone();
    if a.experts.len() != env.skills() {
        bail!(
            "{} expert(s) for a task of {} skills (give one per skill, in skill order)",
            a.experts.len(),
            env.skills()
        );
    }
    if a.noise_scale.is_nan() || a.noise_scale < 0.0 {
        bail!("--noise-scale must be non-negative");
    }
    let mut demos = Demonstrations::default();
    for (skill, dir) in a.experts.iter().enumerate() {
        // The skill's own env: its start (the gripper-pusher's differ) and its reward, so
        // the printed returns are the expert's; the pairs do not keep the reward.
        let mut env = a.task.build(Some(skill), 1)?.remove(0);
        let loaded = ppo_run::load(dir)?;
        let policy = Policy {
            model: loaded.model,
            normalizer: loaded.normalizer,
        };
        if policy.obs_dim() != spec.observation.dim() {
            bail!(
                "{}: the expert takes {} observations, {} has {}",
                dir.display(),
                policy.obs_dim(),
                a.task.name(),
                spec.observation.dim()
            );
        }
        let mut act = |x: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(policy.act(x)?) };
        let std: Vec<f64> = policy.std()?.iter().map(|s| s * a.noise_scale).collect();
        let eps = demos
            .record(
                &mut env,
                &mut act,
                skill,
                a.episodes,
                g.seed * 1000 + 100 * skill as u64,
                &std,
            )
            .with_context(|| format!("rolling out {}", dir.display()))?;
        if !g.quiet {
            let mean = eps.iter().map(|e| e.episode_return).sum::<f64>() / eps.len().max(1) as f64;
            println!(
                "skill {skill}: {} episodes, mean return {mean:.3}",
                eps.len()
            );
        }
    }
    let shuffled = demos.shuffled(g.seed ^ 0x5_4FF1E);
    let root = write_demos(&a.out, &spec, &shuffled, a.overwrite)?;
    if !g.quiet {
        println!(
            "wrote {} shuffled, unlabelled pairs of {} skills to {}",
            shuffled.len(),
            shuffled.skills(),
            root.display()
        );
    }
    Ok(())
}
