//! `closedloop bench sim|render`: throughput of closedloop-sim against Python `mujoco` on
//! the same scene file, measured in the same invocation (bench/reference.py, run with the
//! project's .venv Python or $CLOSEDLOOP_PYTHON), printed as ratios.

use crate::Global;
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use closedloop_sim::Scene;
use closedloop_sim::bench::{render_throughput, sim_throughput};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Benchmark subcommands.
#[derive(Subcommand, Debug)]
pub enum BenchCmd {
    /// Simulation steps/s: single-thread and parallel rollouts vs a Python per-step loop and `mujoco.rollout`.
    Sim(SimArgs),
    /// Rendering frames/s vs Python `mujoco.Renderer` on EGL.
    Render(RenderBenchArgs),
    /// Trajectory-optimisation update time (dynamics fit + LQR-FLM + PI2) vs a NumPy
    /// implementation on the same arrays.
    Traj(super::bench_traj::TrajBenchArgs),
    /// Forward + backward time of the visuomotor net and the TCN vs the same nets in PyTorch.
    Nets(super::bench_nets::NetsBenchArgs),
    /// PPO environment steps/s on reacher_v1 vs a cleanrl-style PyTorch PPO.
    Ppo(super::bench_ppo::PpoBenchArgs),
    /// SimOpt parameter samples/s on drawer_v1 (1 vs all threads) vs the raw simulator rate.
    Simopt(super::bench_simopt::SimOptBenchArgs),
    /// Grasp trials/s of the tactile hand; K-SVD and Batch-OMP vs scikit-learn on the same
    /// tactile patches.
    Tactile(super::bench_tactile::TactileBenchArgs),
}

/// Arguments of `bench sim`.
#[derive(Args, Debug)]
pub struct SimArgs {
    /// Scene name or MJCF path.
    #[arg(long, default_value = "reacher_v1")]
    pub scene: String,
    /// Number of rollouts.
    #[arg(long, default_value_t = 64)]
    pub rollouts: usize,
    /// Steps per rollout.
    #[arg(long, default_value_t = 1000)]
    pub steps: usize,
    /// Thread counts to measure.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Skip the Python reference.
    #[arg(long)]
    pub no_reference: bool,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Arguments of `bench render`.
#[derive(Args, Debug)]
pub struct RenderBenchArgs {
    /// Scene name or MJCF path.
    #[arg(long, default_value = "reacher_v1")]
    pub scene: String,
    /// Camera name.
    #[arg(long, default_value = "top")]
    pub camera: String,
    /// Image size WIDTHxHEIGHT.
    #[arg(long, default_value = "128x128", value_parser = super::render::parse_size)]
    pub size: (usize, usize),
    /// Frames to render.
    #[arg(long, default_value_t = 300)]
    pub frames: usize,
    /// Skip the Python reference.
    #[arg(long)]
    pub no_reference: bool,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn python() -> PathBuf {
    std::env::var_os("CLOSEDLOOP_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let venv = PathBuf::from(".venv/bin/python");
            if venv.exists() {
                venv
            } else {
                PathBuf::from(concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../.venv/bin/python"
                ))
            }
        })
}

fn reference(args: &[String]) -> Result<serde_json::Value> {
    run_python("reference.py", args)
}

/// Runs `bench/<script>` with the project's Python; parses its stdout as JSON.
pub(crate) fn run_python(script: &str, args: &[String]) -> Result<serde_json::Value> {
    run_script(
        &python(),
        "run scripts/setup.sh, or set CLOSEDLOOP_PYTHON",
        script,
        args,
    )
}

/// The optional PyTorch interpreter of scripts/bench-setup.sh (or $CLOSEDLOOP_TORCH_PYTHON).
pub(crate) fn torch_python() -> PathBuf {
    std::env::var_os("CLOSEDLOOP_TORCH_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(".venv-bench/bin/python"))
}

/// Runs `bench/<script>` with the PyTorch interpreter; parses its stdout as JSON.
pub(crate) fn run_torch_python(script: &str, args: &[String]) -> Result<serde_json::Value> {
    run_script(&torch_python(), "run scripts/bench-setup.sh", script, args)
}

/// Runs `bench/<script>` with `py`; `hint` says how to get `py` when it fails.
fn run_script(py: &Path, hint: &str, script: &str, args: &[String]) -> Result<serde_json::Value> {
    let script = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench")).join(script);
    let out = Command::new(py)
        .arg(&script)
        .args(args)
        .output()
        .with_context(|| format!("running {} ({hint})", py.display()))?;
    if !out.status.success() {
        bail!(
            "Python reference {} failed ({hint}): {}",
            script.display(),
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()
                .unwrap_or("")
        );
    }
    serde_json::from_slice(&out.stdout).context("parsing the Python reference's JSON")
}

pub(crate) fn write_json(path: &Option<PathBuf>, v: &serde_json::Value) -> Result<()> {
    if let Some(p) = path {
        closedloop_data::atomic::write_file(p, serde_json::to_string_pretty(v)?.as_bytes())?;
    }
    Ok(())
}

/// Runs a benchmark.
pub fn run(g: Global, c: BenchCmd) -> Result<()> {
    match c {
        BenchCmd::Traj(a) => super::bench_traj::run(g, a),
        BenchCmd::Nets(a) => super::bench_nets::run(g, a),
        BenchCmd::Ppo(a) => super::bench_ppo::run(g, a),
        BenchCmd::Simopt(a) => super::bench_simopt::run(g, a),
        BenchCmd::Tactile(a) => super::bench_tactile::run(g, a),
        BenchCmd::Sim(a) => {
            let scene = Scene::load(&a.scene)?;
            let mut rust = serde_json::Map::new();
            println!(
                "scene {} ({}), {} rollouts x {} steps, state + sensordata recorded every step",
                scene.name,
                scene.path.display(),
                a.rollouts,
                a.steps
            );
            for &t in &a.threads {
                sim_throughput(&scene, a.rollouts.min(4), a.steps.min(100), t)?; // warm-up
                let r = (0..3)
                    .map(|_| sim_throughput(&scene, a.rollouts, a.steps, t))
                    .collect::<Result<Vec<_>, _>>()?;
                let best = r.iter().map(|x| x.per_second).fold(0.0, f64::max);
                println!("  closedloop        {t} thread(s): {best:>12.0} steps/s");
                rust.insert(format!("closedloop_{t}"), best.into());
            }
            let mut out = serde_json::json!({"scene": scene.name, "rollouts": a.rollouts, "steps": a.steps, "closedloop_steps_per_s": rust});
            if !a.no_reference {
                let mut args = vec![
                    "sim".into(),
                    "--scene".into(),
                    scene.path.display().to_string(),
                    "--rollouts".into(),
                    a.rollouts.to_string(),
                    "--steps".into(),
                    a.steps.to_string(),
                    "--threads".into(),
                ];
                args.extend(a.threads.iter().map(|t| t.to_string()));
                let py = reference(&args)?;
                let p = &py["steps_per_s"];
                let loop1 = p["loop_1"].as_f64().unwrap_or(f64::NAN);
                println!("  python per-step loop, 1 thread: {loop1:>12.0} steps/s");
                let mut ratios = serde_json::Map::new();
                for &t in &a.threads {
                    let ro = p[format!("rollout_{t}")].as_f64().unwrap_or(f64::NAN);
                    let ours = rust[&format!("closedloop_{t}")]
                        .as_f64()
                        .unwrap_or(f64::NAN);
                    println!(
                        "  mujoco.rollout    {t} thread(s): {ro:>12.0} steps/s   ratio closedloop/rollout {:.2}",
                        ours / ro
                    );
                    ratios.insert(format!("vs_rollout_{t}"), (ours / ro).into());
                }
                let ours1 = rust
                    .get("closedloop_1")
                    .and_then(|v| v.as_f64())
                    .unwrap_or(f64::NAN);
                println!(
                    "  ratio closedloop 1 thread / python per-step loop: {:.2}",
                    ours1 / loop1
                );
                ratios.insert("vs_loop_1".into(), (ours1 / loop1).into());
                out["python"] = py;
                out["ratios"] = ratios.into();
            }
            write_json(&a.json, &out)
        }
        BenchCmd::Render(a) => {
            let scene = Scene::load(&a.scene)?;
            let (w, h) = a.size;
            let r = render_throughput(&scene, &a.camera, w, h, a.frames)?;
            println!(
                "scene {}, {w}x{h} from '{}', {} frames (step + render + read-back each)",
                scene.name, a.camera, a.frames
            );
            println!("  closedloop (EGL):        {:>8.1} frames/s", r.per_second);
            let mut out = serde_json::json!({"scene": scene.name, "size": [w, h], "camera": a.camera, "frames": a.frames, "closedloop_frames_per_s": r.per_second});
            if !a.no_reference {
                let args = [
                    "render",
                    "--scene",
                    &scene.path.display().to_string(),
                    "--camera",
                    &a.camera,
                    "--width",
                    &w.to_string(),
                    "--height",
                    &h.to_string(),
                    "--frames",
                    &a.frames.to_string(),
                ]
                .map(String::from);
                let py = reference(&args)?;
                let fps = py["frames_per_s"].as_f64().unwrap_or(f64::NAN);
                println!(
                    "  python mujoco.Renderer:  {fps:>8.1} frames/s   ratio {:.2}",
                    r.per_second / fps
                );
                out["python"] = py;
                out["ratio"] = (r.per_second / fps).into();
            }
            let _ = g;
            write_json(&a.json, &out)
        }
    }
}
