//! `closedloop bench simopt`: how fast SimOpt evaluates parameter samples on `drawer_v1` —
//! every sample simulated closed-loop from each real episode's start with one batched policy
//! forward per control step (closedloop-sim2real's lock-stepped rollouts) — on 1 thread and
//! on all threads, as a speed-up over the same evaluation on one thread, beside the
//! foundation's raw single-thread simulator rate on the scene (`bench sim`'s workload:
//! pseudo-random controls from qpos0, no policy — a different contact load, so that ratio
//! is context, not a like-for-like comparison). The policy is an untrained 2×64 tanh actor
//! (the same cost as a trained one).

use super::bench::write_json;
use crate::Global;
use anyhow::Result;
use clap::Args;
use closedloop_nets::{Activation, Backend};
use closedloop_rl::{ActorCritic, ObsNormalizer};
use closedloop_sim::bench::sim_throughput;
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_sim2real::presets::{drawer_cabinet_x, drawer_observed};
use closedloop_sim2real::{
    MeanPolicy, ParamDistribution, ParamSpace, Reality, SceneReality, SimOpt, SimOptConfig,
};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `bench simopt`.
#[derive(Args, Debug)]
pub struct SimOptBenchArgs {
    /// Parameter samples per measurement.
    #[arg(long, default_value_t = 200)]
    pub samples: usize,
    /// Real episodes each sample is simulated against.
    #[arg(long, default_value_t = 3)]
    pub real_episodes: usize,
    /// Thread counts to measure.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs `bench simopt`.
pub fn run(g: Global, a: SimOptBenchArgs) -> Result<()> {
    let scene = Scene::load("drawer_v1")?;
    let space = ParamSpace::new(drawer_cabinet_x(), &scene)?;
    let cfg = SimOptConfig {
        observed: drawer_observed(true),
        real_episodes: a.real_episodes,
        ..SimOptConfig::default()
    };
    let init = ParamDistribution::diagonal(&[0.0], &[0.05])?;
    let opt = SimOpt::new(cfg, scene.clone(), space.clone(), Vec::new(), init.clone())?;
    let env = MujocoEnv::new(&scene, &[])?;
    let (obs_dim, act_dim) = {
        let spec = closedloop_core::Env::spec(&env);
        (spec.observation.dim(), spec.action.dim())
    };
    let frame_skip = env.task().frame_skip() as f64;
    let device = Backend::Flex.device()?;
    let mut policy = MeanPolicy {
        model: ActorCritic::new(obs_dim, act_dim, &[64, 64], Activation::Tanh, -0.5, &device),
        normalizer: ObsNormalizer::new(obs_dim),
    };
    let hidden = vec!["body.pos:cabinet=0.15,0.85,0".parse()?];
    let mut real = SceneReality::new(scene.clone(), hidden)?;
    let names: Vec<String> = drawer_observed(true).into_iter().map(|(n, _)| n).collect();
    let eps = real.rollouts(&mut policy, &names, a.real_episodes, g.seed)?;
    let control_steps: usize = eps.iter().map(|e| e.actions.len()).sum();
    let xi = init.sample(
        &space,
        a.samples,
        &mut closedloop_core::rng_from_seed(g.seed),
    );
    let mut rows = Vec::new();
    for &t in &a.threads {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build()?;
        let start = Instant::now();
        let costs = pool.install(|| opt.costs(&xi, &eps, &mut policy))?;
        let secs = start.elapsed().as_secs_f64();
        anyhow::ensure!(
            costs.iter().all(|c| c.is_finite()),
            "non-finite discrepancy"
        );
        let steps = (a.samples * control_steps) as f64;
        rows.push(serde_json::json!({
            "threads": t,
            "seconds": secs,
            "samples_per_s": a.samples as f64 / secs,
            "control_steps_per_s": steps / secs,
            "sim_steps_per_s": steps * frame_skip / secs,
        }));
    }
    let raw = sim_throughput(&scene, 16, 1000, 1)?;
    let one = rows
        .iter()
        .find(|r| r["threads"] == 1)
        .and_then(|r| r["samples_per_s"].as_f64());
    for r in &mut rows {
        let v = r["sim_steps_per_s"].as_f64().unwrap_or(f64::NAN);
        r["ratio_to_raw_single_thread"] = (v / raw.per_second).into();
        if let (Some(one), Some(s)) = (one, r["samples_per_s"].as_f64()) {
            r["speedup_vs_1_thread"] = (s / one).into();
        }
    }
    let out = serde_json::json!({
        "scene": "drawer_v1",
        "samples": a.samples,
        "real_episodes": a.real_episodes,
        "control_steps_per_sample": control_steps,
        "frame_skip": frame_skip,
        "raw_single_thread_sim_steps_per_s": raw.per_second,
        "simopt": rows,
    });
    println!("{}", serde_json::to_string_pretty(&out)?);
    write_json(&a.json, &out)
}
