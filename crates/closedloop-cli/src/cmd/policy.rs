//! `closedloop policy act`: a PPO/TRPO policy's deterministic action for given
//! observations (one `--obs '[...]'`, or one JSON array per line on stdin), and the
//! `architecture` block its checkpoints and exports carry, so that a PyTorch user can
//! rebuild the net from `config.json` alone.

use crate::Global;
use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use closedloop_nets::NamedTensors;
use std::io::BufRead;
use std::path::PathBuf;

/// `policy` subcommands.
#[derive(Subcommand, Debug)]
pub enum PolicyCmd {
    /// Print the policy's action (its mean, no exploration noise) for observations.
    Act(ActArgs),
}

/// Arguments of `policy act`.
#[derive(Args, Debug)]
pub struct ActArgs {
    /// A PPO/TRPO checkpoint folder (e.g. checkpoints/RUN/final, or its export).
    #[arg(long)]
    pub checkpoint: PathBuf,
    /// One observation as a JSON array, in the order of config.json's `observation`; without
    /// it, one array per line is read from stdin and one action printed per line.
    #[arg(long)]
    pub obs: Option<String>,
}

/// Runs a `policy` subcommand.
pub fn run(_g: Global, c: PolicyCmd) -> Result<()> {
    match c {
        PolicyCmd::Act(a) => act(&a),
    }
}

fn act(a: &ActArgs) -> Result<()> {
    let p = super::ppo_run::load(&a.checkpoint)?;
    let dim = p.normalizer.mean.len();
    let one = |line: &str, at: &str| -> Result<String> {
        let obs: Vec<f64> = serde_json::from_str(line.trim())
            .with_context(|| format!("{at}: not a JSON array of numbers: {}", line.trim()))?;
        if obs.len() != dim {
            bail!(
                "{at}: {} values, the policy observes {dim} (config.json `observation`)",
                obs.len()
            );
        }
        if let Some(i) = obs.iter().position(|v| !v.is_finite()) {
            bail!("{at}: value {i} is not finite");
        }
        let u = closedloop_rl::eval::act(&p.model, &p.normalizer, &obs)?;
        Ok(serde_json::to_string(&u)?)
    };
    match &a.obs {
        Some(line) => println!("{}", one(line, "--obs")?),
        None => {
            for (k, line) in std::io::stdin().lock().lines().enumerate() {
                let line = line.context("stdin")?;
                if line.trim().is_empty() {
                    continue;
                }
                println!("{}", one(&line, &format!("stdin line {}", k + 1))?);
            }
        }
    }
    Ok(())
}

/// The layer list of the MLP whose tensors are `<prefix>.layers.<k>.{weight,bias}`.
fn layers(tensors: &NamedTensors, prefix: &str, hidden_activation: &str) -> Vec<serde_json::Value> {
    let mut k = 0;
    let mut out = Vec::new();
    while let Some((shape, _)) = tensors.get(&format!("{prefix}.layers.{k}.weight")) {
        out.push((k, shape.clone()));
        k += 1;
    }
    let last = out.len().saturating_sub(1);
    out.into_iter()
        .map(|(k, shape)| {
            serde_json::json!({
                "weight": format!("{prefix}.layers.{k}.weight"),
                "bias": format!("{prefix}.layers.{k}.bias"),
                "in": shape.get(1),
                "out": shape.first(),
                "activation": if k == last { serde_json::Value::Null } else { hidden_activation.into() },
            })
        })
        .collect()
}

/// The `architecture` block of a PPO/TRPO checkpoint: input layout and normalisation,
/// the policy's and the value net's layers (PyTorch `nn.Linear` layout, `[out, in]`).
pub fn architecture(config: &serde_json::Value, tensors: &NamedTensors) -> serde_json::Value {
    let activation = config
        .pointer("/train/activation")
        .and_then(|v| v.as_str())
        .unwrap_or("tanh");
    let mut arch = serde_json::json!({
        "input": {
            "size": config.get("obs_dim"),
            "names": config.get("observation"),
            "normalisation": "x = clip((obs - obs_norm.mean) / sqrt(obs_norm.var + 1e-8), -obs_norm_clip, obs_norm_clip)",
        },
        "policy": {
            "layers": layers(tensors, "policy.mean", activation),
            "output": "action mean (what `eval`, `render --checkpoint` and `policy act` apply); exploration samples mean + exp(policy.log_std) * N(0, 1)",
            "log_std": "policy.log_std",
            "action_names": config.get("action"),
            "action_limits": "clipped to each actuator's ctrlrange by the environment",
        },
    });
    let value = layers(tensors, "value.net", activation);
    if !value.is_empty() {
        arch["value"] = serde_json::json!({ "layers": value });
    }
    arch
}

/// Adds the architecture block to a PPO/TRPO checkpoint's config in place (exports of
/// checkpoints written before it existed get it too).
pub fn with_architecture(config: &mut serde_json::Value, tensors: &NamedTensors) {
    if config.get("kind").and_then(|k| k.as_str()) == Some("ppo") {
        config["architecture"] = architecture(config, tensors);
    }
}
