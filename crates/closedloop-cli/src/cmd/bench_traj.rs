//! `closedloop bench traj`: the time of one trajectory-optimisation update (dynamics fit
//! with the GMM prior, an LQR-FLM dual search, a PI2 update — no simulation), against
//! `bench/traj_reference.py`, a NumPy implementation run on the same arrays in the same
//! invocation. The arrays (rollouts of the initial controller on the task) are written as
//! `.npy` files with a `meta.json` of the fixed work sizes into `--out`.

use super::bench::{run_python, write_json};
use crate::Global;
use anyhow::{Context, Result};
use clap::Args;
use closedloop_core::ResolvedCost;
use closedloop_data::npy::write_npy;
use closedloop_repro::run::{build_conditions, make_envs};
use closedloop_sim::Scene;
use closedloop_traj::bench::{BenchConfig, time_update};
use closedloop_traj::controller::row_major;
use closedloop_traj::cost::QuadraticCost;
use closedloop_traj::samples::sample;
use closedloop_traj::{Samples, Tvlg};
use std::path::{Path, PathBuf};

/// Arguments of `bench traj`.
#[derive(Args, Debug)]
pub struct TrajBenchArgs {
    /// Task (scene name).
    #[arg(long, default_value = "gripper_pusher_v1")]
    pub task: String,
    /// Rollouts in the batch.
    #[arg(long, default_value_t = 20)]
    pub samples: usize,
    /// Timed repetitions (medians are reported).
    #[arg(long, default_value_t = 5)]
    pub reps: usize,
    /// Where the .npy arrays go.
    #[arg(long, default_value = "out/bench_traj")]
    pub out: PathBuf,
    /// Skip the NumPy reference.
    #[arg(long)]
    pub no_reference: bool,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn stack<'a>(rows: impl IntoIterator<Item = &'a [f64]>) -> Vec<f64> {
    rows.into_iter().flat_map(|r| r.iter().copied()).collect()
}

fn write_arrays(dir: &Path, s: &Samples, c: &Tvlg, q: &QuadraticCost) -> Result<()> {
    let (n, t, dx, du) = (s.len(), s.horizon(), s.dx(), s.du());
    let dz = dx + du;
    let w = |name: &str, shape: &[usize], v: Vec<f64>| {
        write_npy(&dir.join(format!("{name}.npy")), shape, &v)
    };
    w(
        "x",
        &[n, t + 1, dx],
        stack(s.x.iter().flatten().map(|v| v.as_slice())),
    )?;
    w(
        "u",
        &[n, t, du],
        stack(s.u.iter().flatten().map(|v| v.as_slice())),
    )?;
    w(
        "noise",
        &[n, t, du],
        stack(s.noise.iter().flatten().map(|v| v.as_slice())),
    )?;
    w("cost", &[n, t + 1], stack(s.cost.iter().map(Vec::as_slice)))?;
    // The controller in its checkpoint layout: K [T,du,dx], k [T,du], C [T,du,du].
    for (name, shape, values) in c.to_arrays() {
        w(name, &shape, values)?;
    }
    w(
        "cm",
        &[t + 1, dz, dz],
        q.cm.iter().flat_map(row_major).collect(),
    )?;
    w("cv", &[t + 1, dz], stack(q.cv.iter().map(|v| v.as_slice())))?;
    w("cc", &[t + 1], q.cc.clone())?;
    Ok(())
}

/// Runs `bench traj`.
pub fn run(g: Global, a: TrajBenchArgs) -> Result<()> {
    let scene = Scene::load(&a.task)?;
    let mut envs = make_envs(&scene, rayon::current_num_threads())?;
    let spec = closedloop_core::Env::spec(&envs[0]).clone();
    let cost = ResolvedCost::resolve(envs[0].cost_spec(), &spec.observation.names)
        .context("binding the task's cost")?;
    let cond = build_conditions(&mut envs[0], "1", g.seed)?.remove(0);
    let (t, dx, du) = (
        spec.max_episode_steps,
        spec.observation.dim(),
        spec.action.dim(),
    );
    let controller = Tvlg::constant(t, dx, &vec![0.0; du], 0.09);
    let s = sample(&mut envs, &controller, &cond, a.samples, t, &cost, g.seed)?;
    let q = QuadraticCost::from_samples(&cost, &s);
    std::fs::create_dir_all(&a.out)?;
    write_arrays(&a.out, &s, &controller, &q)?;
    let cfg = BenchConfig {
        reps: a.reps,
        ..BenchConfig::default()
    };
    closedloop_data::atomic::write_file(
        &a.out.join("meta.json"),
        serde_json::to_string_pretty(&cfg)?.as_bytes(),
    )?;
    // One untimed warm-up, then the timed repetitions.
    time_update(&s, &controller, &q, &BenchConfig { reps: 1, ..cfg });
    let ours = time_update(&s, &controller, &q, &cfg);
    println!(
        "task {}, {} rollouts x {t} steps, dx {dx}, du {du}; {} clusters x {} EM iterations, {} LQR passes",
        scene.name, a.samples, cfg.clusters, cfg.em_iterations, cfg.lqr_passes
    );
    println!(
        "{:<12} {:>12} {:>12} {:>12} {:>12}",
        "", "dynamics s", "lqr s", "pi2 s", "total s"
    );
    println!(
        "{:<12} {:>12.5} {:>12.5} {:>12.5} {:>12.5}",
        "closedloop", ours.dynamics_s, ours.lqr_s, ours.pi2_s, ours.total_s
    );
    let mut out = serde_json::json!({
        "task": scene.name, "samples": a.samples, "horizon": t, "dx": dx, "du": du,
        "threads": rayon::current_num_threads(), "config": cfg, "closedloop": ours,
    });
    if !a.no_reference {
        let py = run_python("traj_reference.py", &[a.out.display().to_string()])?;
        let get = |k: &str| py[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "{:<12} {:>12.5} {:>12.5} {:>12.5} {:>12.5}",
            "numpy",
            get("dynamics_s"),
            get("lqr_s"),
            get("pi2_s"),
            get("total_s")
        );
        let ratios = serde_json::json!({
            "dynamics": get("dynamics_s") / ours.dynamics_s,
            "lqr": get("lqr_s") / ours.lqr_s,
            "pi2": get("pi2_s") / ours.pi2_s,
            "total": get("total_s") / ours.total_s,
        });
        println!(
            "{:<12} {:>11.1}x {:>11.1}x {:>11.1}x {:>11.1}x   (numpy time / closedloop time)",
            "speed-up",
            ratios["dynamics"].as_f64().unwrap_or(f64::NAN),
            ratios["lqr"].as_f64().unwrap_or(f64::NAN),
            ratios["pi2"].as_f64().unwrap_or(f64::NAN),
            ratios["total"].as_f64().unwrap_or(f64::NAN)
        );
        out["numpy"] = py;
        out["speedup"] = ratios;
    }
    write_json(&a.json, &out)
}
