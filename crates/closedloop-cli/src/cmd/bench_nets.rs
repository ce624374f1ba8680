//! `closedloop bench nets`: forward + backward time of the visuomotor net and the TCN
//! (closedloop-nets on Burn's flex CPU backend) against the same architectures in PyTorch
//! (bench/nets_torch.py), in the same invocation, with the same thread count (rayon's, set
//! by RAYON_NUM_THREADS, and torch.set_num_threads). PyTorch comes from the optional
//! `.venv-bench` of scripts/bench-setup.sh (or $CLOSEDLOOP_TORCH_PYTHON).

use super::bench::{run_torch_python, write_json};
use crate::Global;
use anyhow::{Result, bail};
use burn::tensor::{Device, Distribution, Tensor};
use clap::Args;
use closedloop_nets::{TcnConfig, VisuomotorConfig};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `bench nets`.
#[derive(Args, Debug)]
pub struct NetsBenchArgs {
    /// Models: visuomotor, tcn.
    #[arg(long, value_delimiter = ',', default_value = "visuomotor,tcn")]
    pub models: Vec<String>,
    /// Presets: small, thesis.
    #[arg(long, value_delimiter = ',', default_value = "small,thesis")]
    pub presets: Vec<String>,
    /// Batch sizes.
    #[arg(long, value_delimiter = ',', default_value = "8,32")]
    pub batches: Vec<usize>,
    /// Timed repetitions per case (after one warm-up); the median is reported.
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
    /// Skip the PyTorch reference.
    #[arg(long)]
    pub no_reference: bool,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median seconds of forward + backward of one case.
fn time_case(model: &str, preset: &str, batch: usize, repeats: usize) -> Result<f64> {
    let device = Device::flex().autodiff();
    let (net, (h, w)): (Box<dyn Fn(Tensor<4>) -> Result<Tensor<2>>>, _) = match (model, preset) {
        ("visuomotor", p) => {
            let cfg = if p == "thesis" {
                VisuomotorConfig::thesis()
            } else {
                VisuomotorConfig::small()
            };
            let size = (cfg.height, cfg.width);
            let net = cfg.init(&device)?;
            (Box::new(move |x| Ok(net.pose(x))), size)
        }
        ("tcn", p) => {
            let cfg = if p == "thesis" {
                TcnConfig::thesis()
            } else {
                TcnConfig::small()
            };
            let size = (cfg.height, cfg.width);
            let net = cfg.init(&device)?;
            (Box::new(move |x| Ok(net.forward(x)?)), size)
        }
        (m, _) => bail!("unknown model '{m}': expected visuomotor or tcn"),
    };
    let x = Tensor::<4>::random([batch, 3, h, w], Distribution::Default, &device);
    let mut times = Vec::with_capacity(repeats);
    for r in 0..=repeats {
        let t0 = Instant::now();
        let grads = net(x.clone())?.sum().backward();
        drop(grads);
        if r > 0 {
            times.push(t0.elapsed().as_secs_f64());
        }
    }
    Ok(median(times))
}

/// Runs `bench nets`.
pub fn run(_g: Global, a: NetsBenchArgs) -> Result<()> {
    let threads = rayon::current_num_threads();
    let mut cases = Vec::new();
    for m in &a.models {
        for p in &a.presets {
            if p != "small" && p != "thesis" {
                bail!("unknown preset '{p}': expected small or thesis");
            }
            for &b in &a.batches {
                cases.push(serde_json::json!({
                    "model": m, "preset": p, "batch": b, "repeats": a.repeats.max(1),
                    "threads": threads,
                }));
            }
        }
    }
    let reference = if a.no_reference {
        None
    } else {
        Some(run_torch_python(
            "nets_torch.py",
            &[serde_json::to_string(&cases)?],
        )?)
    };
    println!(
        "{:<11} {:<7} {:>6} {:>12} {:>12} {:>8}   ({threads} threads)",
        "model", "preset", "batch", "burn s", "torch s", "ratio"
    );
    let mut rows = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let (m, p) = (
            c["model"].as_str().unwrap_or(""),
            c["preset"].as_str().unwrap_or(""),
        );
        let b = c["batch"].as_u64().unwrap_or(1) as usize;
        let ours = time_case(m, p, b, a.repeats.max(1))?;
        let torch = reference
            .as_ref()
            .and_then(|r| r["results"][i]["seconds"].as_f64());
        let ratio = torch.map(|t| ours / t);
        println!(
            "{m:<11} {p:<7} {b:>6} {ours:>12.4} {:>12} {:>8}",
            torch.map_or("-".into(), |t| format!("{t:.4}")),
            ratio.map_or("-".into(), |r| format!("{r:.2}x"))
        );
        rows.push(serde_json::json!({
            "model": m, "preset": p, "batch": b, "burn_seconds": ours,
            "torch_seconds": torch, "ratio_burn_over_torch": ratio,
        }));
    }
    write_json(
        &a.json,
        &serde_json::json!({
            "threads": threads,
            "torch": reference.as_ref().map(|r| r["torch"].clone()),
            "results": rows,
        }),
    )
}
