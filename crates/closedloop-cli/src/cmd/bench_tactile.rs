//! `closedloop bench tactile`: grasp trials simulated per second (1 and `--threads`
//! threads), and the K-SVD dictionary learning and Batch-OMP coding of ST-HMP against
//! scikit-learn (`bench/tactile_sklearn.py`: `DictionaryLearning`, `orthogonal_mp_gram`)
//! on the same tactile patches, written as `.npy` into `--out`, in the same invocation.
//! scikit-learn's dictionary learner is not K-SVD (it alternates L1 coding by coordinate
//! descent with block updates); the comparison is of the same job — M codewords for the
//! same patches in the same number of iterations — not of one algorithm.

use super::bench::{run_torch_python, write_json};
use crate::Global;
use anyhow::Result;
use clap::Args;
use closedloop_data::npy::write_npy;
use closedloop_sim::Scene;
use closedloop_tactile::hand::{CollectSpec, GraspObject, SCENE, TrialConfig, collect};
use closedloop_tactile::sthmp::training_patches;
use closedloop_tactile::{KsvdConfig, learn};
use nalgebra::DMatrix;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `bench tactile`.
#[derive(Args, Debug)]
pub struct TactileBenchArgs {
    /// Grasp trials per object (cylinder and box).
    #[arg(long, default_value_t = 20)]
    pub trials: usize,
    /// Threads for the parallel trial rate.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Tactile patches for the dictionary (evenly subsampled).
    #[arg(long, default_value_t = 20_000)]
    pub patches: usize,
    /// Codewords M.
    #[arg(long, default_value_t = 32)]
    pub atoms: usize,
    /// Non-zeros K per code.
    #[arg(long, default_value_t = 3)]
    pub sparsity: usize,
    /// Dictionary-learning iterations.
    #[arg(long, default_value_t = 10)]
    pub iterations: usize,
    /// Folder of the shared arrays.
    #[arg(long, default_value = "bench-tactile")]
    pub out: PathBuf,
    /// Skip the scikit-learn reference.
    #[arg(long)]
    pub no_reference: bool,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs the benchmark.
pub fn run(g: Global, a: TactileBenchArgs) -> Result<()> {
    let scene = Scene::load(SCENE)?;
    let cfg = TrialConfig::default();
    let rate = |threads: usize| -> Result<(f64, Vec<closedloop_tactile::dataset::GraspTrial>)> {
        let spec = CollectSpec {
            objects: vec![GraspObject::Cylinder, GraspObject::Box],
            trials: a.trials,
            noise_scale: 1.0,
            seed: g.seed,
            threads,
        };
        let t0 = Instant::now();
        let trials = collect(&scene, &cfg, &spec, &|_, _| {})?;
        Ok((trials.len() as f64 / t0.elapsed().as_secs_f64(), trials))
    };
    // Warm-up (model compilation, first touches of memory), then the timed runs.
    let _ = rate(1)?;
    let (rate1, trials) = rate(1)?;
    let (rate_n, _) = rate(a.threads)?;
    let sim_s = cfg.grasp_s() + cfg.shake_total_s();
    println!(
        "grasp trials/s: {rate1:.1} on 1 thread, {rate_n:.1} on {} ({sim_s:.2} s simulated each, {:.0}x real time on 1 thread)",
        a.threads,
        rate1 * sim_s
    );
    let images = trials
        .iter()
        .map(|t| t.sequence.images())
        .collect::<Result<Vec<_>, _>>()?;
    let refs: Vec<&[Vec<Vec<f64>>]> = images.iter().map(Vec::as_slice).collect();
    let all = training_patches(&refs, 3)?;
    let stride = all.ncols().div_ceil(a.patches.max(1)).max(1);
    let cols: Vec<usize> = (0..all.ncols()).step_by(stride).collect();
    let y = DMatrix::from_fn(all.nrows(), cols.len(), |r, c| all[(r, cols[c])]);
    let ksvd = KsvdConfig {
        atoms: a.atoms,
        sparsity: a.sparsity,
        iterations: a.iterations,
        seed: g.seed,
    };
    let t0 = Instant::now();
    let dict = learn(&y, &ksvd)?;
    let ksvd_s = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let codes = dict.coder.encode_all(&y, a.sparsity)?;
    let omp_s = t0.elapsed().as_secs_f64();
    let rmse = ((&y - dict.coder.dictionary() * &codes).norm_squared() / y.len() as f64).sqrt();
    std::fs::create_dir_all(&a.out)?;
    // Column-major H × N is row-major N × H: one patch per row, one codeword per row.
    write_npy(
        &a.out.join("patches.npy"),
        &[y.ncols(), y.nrows()],
        y.as_slice(),
    )?;
    let d = dict.coder.dictionary();
    write_npy(
        &a.out.join("dictionary.npy"),
        &[d.ncols(), d.nrows()],
        d.as_slice(),
    )?;
    let n = y.ncols() as f64;
    println!(
        "{} patches of 3 x 3, {} codewords, K = {}, {} iterations",
        y.ncols(),
        a.atoms,
        a.sparsity,
        a.iterations
    );
    println!(
        "{:<14} {:>14} {:>14} {:>12}",
        "", "learn s", "OMP codes/s", "RMSE"
    );
    println!(
        "{:<14} {:>14.3} {:>14.0} {:>12.4}",
        "closedloop",
        ksvd_s,
        n / omp_s,
        rmse
    );
    let mut out = serde_json::json!({
        "trials_per_s_1_thread": rate1, "trials_per_s_threads": rate_n, "threads": a.threads,
        "patches": y.ncols(), "atoms": a.atoms, "sparsity": a.sparsity,
        "iterations": a.iterations,
        "closedloop": {"learn_s": ksvd_s, "omp_s": omp_s, "omp_codes_per_s": n / omp_s, "rmse": rmse},
    });
    if !a.no_reference {
        let args = [
            a.out.display().to_string(),
            a.atoms.to_string(),
            a.sparsity.to_string(),
            a.iterations.to_string(),
        ];
        let py = run_torch_python("tactile_sklearn.py", &args)?;
        let get = |k: &str| py[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "{:<14} {:>14.3} {:>14.0} {:>12.4}",
            "scikit-learn",
            get("learn_s"),
            n / get("omp_s"),
            get("rmse")
        );
        println!(
            "ratios (scikit-learn time / closedloop time): dictionary {:.2}, OMP on the same dictionary {:.2}",
            get("learn_s") / ksvd_s,
            get("omp_s") / omp_s
        );
        out["scikit_learn"] = py;
    }
    write_json(&a.json, &out)
}
