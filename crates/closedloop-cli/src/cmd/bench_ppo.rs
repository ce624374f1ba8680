//! `closedloop bench ppo`: environment steps per second of whole PPO iterations (parallel
//! collection + minibatch update) against a cleanrl-style PyTorch PPO on the same MJCF
//! through Python `mujoco` (bench/ppo_torch.py), with the same agents, steps, epochs,
//! minibatch, network and thread count, in the same invocation. The KL early stop is off on
//! both sides so that both run every epoch.

use super::bench::{run_torch_python, write_json};
use crate::Global;
use anyhow::Result;
use clap::Args;
use closedloop_rl::{Ppo, PpoConfig};
use closedloop_sim::{MujocoEnv, Scene};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `bench ppo`.
#[derive(Args, Debug)]
pub struct PpoBenchArgs {
    /// Parallel agents.
    #[arg(long, default_value_t = 8)]
    pub agents: usize,
    /// Steps per agent per iteration.
    #[arg(long, default_value_t = 256)]
    pub steps: usize,
    /// Timed iterations.
    #[arg(long, default_value_t = 5)]
    pub iterations: usize,
    /// Skip the PyTorch reference.
    #[arg(long)]
    pub no_reference: bool,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs `bench ppo` on reacher_v1.
pub fn run(g: Global, a: PpoBenchArgs) -> Result<()> {
    let scene = Scene::load("reacher_v1")?;
    let config = PpoConfig {
        agents: a.agents,
        steps_per_agent: a.steps,
        target_kl: None,
        seed: g.seed,
        ..PpoConfig::default()
    };
    let mut envs: Vec<MujocoEnv> = (0..a.agents)
        .map(|_| MujocoEnv::new(&scene, &[]))
        .collect::<Result<_, _>>()?;
    let mut ppo = Ppo::new(config.clone(), 8, 2, closedloop_nets::Backend::Flex)?;
    let t0 = Instant::now();
    for _ in 0..a.iterations {
        ppo.iteration(&mut envs)?;
    }
    let secs = t0.elapsed().as_secs_f64();
    let ours = (a.iterations * a.agents * a.steps) as f64 / secs;
    let threads = rayon::current_num_threads();
    let reference = if a.no_reference {
        None
    } else {
        let args = serde_json::json!({
            "scene": scene.path.display().to_string(), "agents": a.agents, "steps": a.steps,
            "iterations": a.iterations, "epochs": config.epochs,
            "minibatch_per_agent": config.minibatch_per_agent, "hidden": config.hidden,
            "threads": threads,
        });
        Some(run_torch_python("ppo_torch.py", &[args.to_string()])?)
    };
    let theirs = reference
        .as_ref()
        .and_then(|r| r["env_steps_per_s"].as_f64());
    println!(
        "PPO on reacher_v1, {} agents × {} steps × {} iterations, {threads} threads: closedloop {ours:.0} env steps/s{}",
        a.agents,
        a.steps,
        a.iterations,
        theirs.map_or(String::new(), |t| format!(
            ", PyTorch/cleanrl {t:.0} ({:.2}x)",
            ours / t
        ))
    );
    write_json(
        &a.json,
        &serde_json::json!({
            "agents": a.agents, "steps": a.steps, "iterations": a.iterations, "threads": threads,
            "closedloop_env_steps_per_s": ours, "torch": reference,
            "ratio": theirs.map(|t| ours / t),
        }),
    )
}
