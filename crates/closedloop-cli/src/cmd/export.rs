//! `closedloop checkpoint export`: a checkpoint folder for use outside closedloop —
//! safetensors with PyTorch-style names and layouts (Linear `[out, in]`, conv
//! `[out, in, kh, kw]`) plus a `config.json` that describes the architecture.
//!
//! Two sources: `--from` a PPO/TRPO checkpoint (optionally `--policy-only`, dropping the
//! value net), or `--model visuomotor-small|visuomotor-thesis` for a freshly initialised
//! Fig. 2.2 network (seeded by `--seed`; the starting point of pose pre-training, and what
//! the PyTorch interoperability test loads).

use anyhow::{Result, bail};
use closedloop_data::Checkpoint;
use closedloop_nets::{Backend, VisuomotorConfig, named_tensors};
use std::path::{Path, PathBuf};

/// Writes the export; returns the folder.
pub fn export(
    from: Option<&Path>,
    model: Option<&str>,
    policy_only: bool,
    out: &Path,
    seed: u64,
) -> Result<PathBuf> {
    match (from, model) {
        (Some(dir), None) => {
            let mut ck = Checkpoint::load(dir)?;
            if policy_only {
                if ck.config.get("kind").and_then(|k| k.as_str()) != Some("ppo") {
                    bail!("--policy-only needs a PPO/TRPO checkpoint");
                }
                ck.tensors.retain(|n, _| !n.starts_with("value."));
                ck.config["exported"] = "policy".into();
            }
            super::policy::with_architecture(&mut ck.config, &ck.tensors);
            Ok(Checkpoint::save(out, &ck.tensors, &ck.config, &ck.metrics)?)
        }
        (None, Some(name)) => {
            let cfg = match name {
                "visuomotor-small" => VisuomotorConfig::small(),
                "visuomotor-thesis" => VisuomotorConfig::thesis(),
                other => {
                    bail!("unknown model '{other}': expected visuomotor-small or visuomotor-thesis")
                }
            };
            let device = Backend::Flex.device()?;
            let net = closedloop_nets::device::try_seeded(&device, seed, || cfg.init(&device))?;
            let config = serde_json::json!({
                "kind": "visuomotor",
                "architecture": cfg,
                "input": "[batch, 3, height, width] float images; feature points (x, y) per map",
                "seed": seed,
            });
            Ok(Checkpoint::save(
                out,
                &named_tensors(&net)?,
                &config,
                &serde_json::json!({}),
            )?)
        }
        _ => bail!("pass exactly one of --from CHECKPOINT or --model NAME"),
    }
}
