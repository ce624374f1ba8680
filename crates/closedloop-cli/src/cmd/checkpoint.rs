//! `closedloop checkpoint inspect|export` (export: see [`super::export`]). Inspect: tensors, parameter count, config and metrics of a
//! checkpoint folder, optionally checked against the tensors another checkpoint (or a JSON
//! list of `{"name", "shape"}`) has.

use crate::Global;
use anyhow::{Context, Result, bail};
use clap::Subcommand;
use closedloop_data::{Checkpoint, TensorSpec};
use std::path::{Path, PathBuf};

/// Checkpoint subcommands.
#[derive(Subcommand, Debug)]
pub enum CheckpointCmd {
    /// Show a checkpoint's tensors, config and metrics.
    Inspect {
        /// Checkpoint folder (model.safetensors + config.json + metrics.json).
        dir: PathBuf,
        /// Fail unless the tensors match this checkpoint folder or JSON list of {name, shape}.
        #[arg(long)]
        expect: Option<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write a checkpoint with PyTorch-style names and an architecture config.json.
    Export {
        /// A PPO/TRPO checkpoint folder to export.
        #[arg(long)]
        from: Option<PathBuf>,
        /// Or a freshly initialised network: visuomotor-small, visuomotor-thesis.
        #[arg(long)]
        model: Option<String>,
        /// With --from: keep only the policy (drop the value net).
        #[arg(long)]
        policy_only: bool,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Replace an existing export (one closedloop wrote).
        #[arg(long)]
        overwrite: bool,
    },
}

fn expected(path: &Path) -> Result<Vec<TensorSpec>> {
    if path.is_dir() {
        return Ok(Checkpoint::load(path)?.specs());
    }
    #[derive(serde::Deserialize)]
    struct Spec {
        name: String,
        shape: Vec<usize>,
    }
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let specs: Vec<Spec> = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: expected a JSON list of {{name, shape}}",
            path.display()
        )
    })?;
    Ok(specs
        .into_iter()
        .map(|s| TensorSpec {
            name: s.name,
            shape: s.shape,
        })
        .collect())
}

/// Runs a checkpoint subcommand.
pub fn run(g: Global, c: CheckpointCmd) -> Result<()> {
    let (dir, expect, json) = match c {
        CheckpointCmd::Inspect { dir, expect, json } => (dir, expect, json),
        CheckpointCmd::Export {
            from,
            model,
            policy_only,
            out,
            overwrite,
        } => {
            if std::fs::read_dir(&out).is_ok_and(|mut d| d.next().is_some()) && !overwrite {
                bail!(
                    "{} already exists (pass --overwrite to replace it)",
                    out.display()
                );
            }
            let dir = super::export::export(
                from.as_deref(),
                model.as_deref(),
                policy_only,
                &out,
                g.seed,
            )?;
            if !g.quiet {
                println!("exported {}", dir.display());
            }
            return Ok(());
        }
    };
    let ck = Checkpoint::load(&dir)?;
    if let Some(e) = expect {
        ck.check(&expected(&e)?)?;
    }
    if json {
        let out = serde_json::json!({
            "dir": dir.display().to_string(),
            "tensors": ck.specs(),
            "parameters": ck.num_parameters(),
            "config": ck.config,
            "metrics": ck.metrics,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "checkpoint {} — {} tensors, {} parameters",
        dir.display(),
        ck.tensors.len(),
        ck.num_parameters()
    );
    for s in ck.specs() {
        println!("  {:<40} {:?}", s.name, s.shape);
    }
    println!("config:  {}", ck.config);
    println!("metrics: {}", ck.metrics);
    Ok(())
}
