//! `closedloop eval`: noise-free evaluation of a saved checkpoint. A PPO/TRPO checkpoint
//! runs its policy's mean action on `--episodes` seeded resets. A trajectory-RL one: the local
//! controllers on their training conditions, and the global policy (if any) on the training
//! conditions and on `--episodes` new random instances (thesis Sec. 3.6.1: 300 test
//! conditions on the reacher).

use super::traj_run::load_final;
use crate::Global;
use anyhow::{Context, Result};
use clap::Args;
use closedloop_core::{ResolvedCost, SeedSeq};
use closedloop_data::atomic::write_file;
use closedloop_repro::run::make_envs;
use closedloop_sim::Scene;
use closedloop_traj::eval::{Episode, EvalSummary, evaluate};
use closedloop_traj::policy::NoisyGlobal;
use closedloop_traj::{Condition, NoisyPolicy};
use std::path::PathBuf;

/// Arguments of `eval`.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct EvalArgs {
    /// What else to evaluate.
    #[command(subcommand)]
    pub what: Option<EvalCmd>,
    /// Checkpoint folder written by `train traj` (e.g. checkpoints/<run>/final).
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Random test instances for the global policy.
    #[arg(long, default_value_t = 300)]
    pub episodes: usize,
    /// Simulation threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Also write the summaries as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Evaluations with their own arguments.
#[derive(clap::Subcommand, Debug)]
pub enum EvalCmd {
    /// A TCN checkpoint or baseline: alignment and attribute-classification errors (ch. 5).
    Tcn(super::tcn::TcnEvalArgs),
    /// A GAIL / intention-GAN generator: per-intention rollouts, targets covered, mutual
    /// information (ch. 6).
    Imitation(super::imitation_gan::ImitationEvalArgs),
}

/// Runs `eval` on a trajectory-RL or a policy-gradient checkpoint (told apart by the
/// `kind` in its config.json), or `eval tcn`.
pub fn run(g: Global, mut a: EvalArgs) -> Result<()> {
    match a.what.take() {
        Some(EvalCmd::Tcn(t)) => return super::tcn::eval(g, t),
        Some(EvalCmd::Imitation(i)) => return super::imitation_gan::eval(g, i),
        None => {}
    }
    let Some(checkpoint) = a.checkpoint.clone() else {
        anyhow::bail!("give --checkpoint DIR (or a subcommand: eval tcn, eval imitation)");
    };
    let kind = closedloop_data::Checkpoint::load_config(&checkpoint)?
        .get("kind")
        .and_then(|k| k.as_str().map(String::from));
    if kind.as_deref() == Some("ppo") {
        return eval_ppo(g, &a, &checkpoint);
    }
    let loaded = load_final(&checkpoint)?;
    let scene = Scene::load(&loaded.task)?;
    let mut envs = make_envs(&scene, a.threads.unwrap_or_else(rayon::current_num_threads))?;
    let cost = bound_cost(&envs[0])?;
    let mut out: Vec<(&str, EvalSummary, Vec<Episode>)> = Vec::new();
    let locals: Vec<&dyn NoisyPolicy> = loaded
        .locals
        .iter()
        .map(|c| c as &dyn NoisyPolicy)
        .collect();
    let eps = evaluate(
        &mut envs,
        &locals,
        &loaded.conditions,
        loaded.horizon,
        &cost,
    )?;
    out.push(("local_train", EvalSummary::of(&eps), eps));
    if let Some(p) = &loaded.policy {
        let noisy = NoisyGlobal::new(p.as_ref_dyn());
        let on_train: Vec<&dyn NoisyPolicy> = loaded
            .conditions
            .iter()
            .map(|_| &noisy as &dyn NoisyPolicy)
            .collect();
        let eps = evaluate(
            &mut envs,
            &on_train,
            &loaded.conditions,
            loaded.horizon,
            &cost,
        )?;
        out.push(("global_train", EvalSummary::of(&eps), eps));
        let seeds = SeedSeq::new(g.seed ^ 0x7E57);
        let test: Vec<Condition> = (0..a.episodes)
            .map(|i| Condition::from_seed(seeds.child(i as u64)))
            .collect();
        let pols: Vec<&dyn NoisyPolicy> = test.iter().map(|_| &noisy as &dyn NoisyPolicy).collect();
        let eps = evaluate(&mut envs, &pols, &test, loaded.horizon, &cost)?;
        out.push(("global_test", EvalSummary::of(&eps), eps));
    }
    let distance = cost.distance_name().unwrap_or("distance");
    if !g.quiet {
        println!(
            "{:<14} {:>9} {:>12} {:>16} {:>9}",
            "evaluation",
            "episodes",
            "mean cost",
            format!("final {distance}"),
            "success"
        );
        for (k, s, _) in &out {
            println!(
                "{k:<14} {:>9} {:>12.4} {:>16.4} {:>8.1}%",
                s.episodes,
                s.mean_cost,
                s.mean_final_distance,
                100.0 * s.success_rate
            );
        }
    }
    if let Some(path) = &a.json {
        // Each summary with its episodes (condition index, cost, final distance, success).
        let map: serde_json::Map<String, serde_json::Value> = out
            .iter()
            .map(|(k, s, eps)| {
                let mut v = serde_json::to_value(s)?;
                let per: Vec<serde_json::Value> = eps
                    .iter()
                    .enumerate()
                    .map(|(i, e)| {
                        serde_json::json!({"condition": i, "cost": e.cost,
                            "final_distance": e.final_distance, "success": e.success})
                    })
                    .collect();
                v["distance"] = serde_json::json!(distance);
                v["per_episode"] = serde_json::Value::Array(per);
                Ok((k.to_string(), v))
            })
            .collect::<Result<_>>()?;
        write_file(path, serde_json::to_string_pretty(&map)?.as_bytes())?;
    }
    Ok(())
}

/// Deterministic episodes of a PPO/TRPO policy on `--episodes` seeded resets.
fn eval_ppo(g: Global, a: &EvalArgs, checkpoint: &std::path::Path) -> Result<()> {
    let loaded = super::ppo_run::load(checkpoint)?;
    let scene = Scene::load(&loaded.task)?;
    let mut envs = make_envs(&scene, a.threads.unwrap_or_else(rayon::current_num_threads))?;
    let cost = task_cost(&envs[0])?;
    let eps = closedloop_rl::eval::evaluate(
        &loaded.model,
        &loaded.normalizer,
        &mut envs,
        a.episodes,
        g.seed ^ 0x7E57,
        cost.as_ref(),
    )?;
    let summary = closedloop_rl::eval::EvalSummary::of(&eps);
    let (mean, sd, success) = (
        summary.mean_return,
        summary.std_return,
        summary.success_rate,
    );
    let distance = cost
        .as_ref()
        .and_then(|c| c.distance_name().map(String::from));
    if !g.quiet {
        let d = summary
            .mean_final_distance
            .map(|d| {
                format!(
                    ", final {} {d:.4}",
                    distance.as_deref().unwrap_or("distance")
                )
            })
            .unwrap_or_default();
        println!(
            "policy on {}: {} episodes, mean return {mean:.4} ± {sd:.4}{d}, success {:.1}%",
            loaded.task,
            eps.len(),
            100.0 * success
        );
    }
    if let Some(path) = &a.json {
        let out = serde_json::json!({
            "task": loaded.task, "episodes": eps.len(), "mean_return": mean,
            "std_return": sd, "success_rate": success,
            "mean_final_distance": summary.mean_final_distance, "distance": distance,
            "per_episode": eps,
            "algo": loaded.algo, "trained_with": loaded.train,
        });
        write_file(path, serde_json::to_string_pretty(&out)?.as_bytes())?;
    }
    Ok(())
}

/// The task's cost bound to its observation.
fn bound_cost(env: &closedloop_sim::MujocoEnv) -> Result<ResolvedCost> {
    closedloop_repro::run::task_cost(env).context("binding the task's cost to its observation")
}

/// The task's cost, for the headline distance; None for a scene whose cost has no state
/// term (a generic MJCF).
pub(crate) fn task_cost(env: &closedloop_sim::MujocoEnv) -> Result<Option<ResolvedCost>> {
    let cost = bound_cost(env)?;
    Ok(cost.distance_name().is_some().then_some(cost))
}
