//! What `train ppo|trpo`, `eval` and `checkpoint export` share about policy-gradient
//! checkpoints: the actor-critic's tensors under PyTorch-style names plus the observation
//! normaliser (`obs_norm.mean`, `obs_norm.var`), and a `config.json` with `kind: "ppo"`, the
//! task, the observation/action names and the training settings — enough to rebuild the nets.

use anyhow::{Context, Result, bail};
use closedloop_core::EnvSpec;
use closedloop_data::Checkpoint;
use closedloop_nets::Activation;
use closedloop_nets::{Backend, NamedTensors, load_named};
use closedloop_rl::{ActorCritic, ObsNormalizer};
use std::path::{Path, PathBuf};

/// A loaded policy-gradient checkpoint.
pub struct LoadedPpo {
    /// Task the policy was trained on.
    pub task: String,
    /// `ppo` or `trpo`.
    pub algo: String,
    /// Settings it was trained with (the algorithm's config as JSON).
    pub train: serde_json::Value,
    /// The actor-critic (inference device).
    pub model: ActorCritic,
    /// Observation normaliser.
    pub normalizer: ObsNormalizer,
}

fn f32s(v: &[f64]) -> Vec<f32> {
    v.iter().map(|&x| x as f32).collect()
}

/// Writes a checkpoint folder for the actor-critic `tensors` and normaliser.
#[allow(clippy::too_many_arguments)]
pub fn save(
    dir: &Path,
    task: &str,
    spec: &EnvSpec,
    algo: &str,
    config: &serde_json::Value,
    mut tensors: NamedTensors,
    normalizer: &ObsNormalizer,
    metrics: &serde_json::Value,
) -> Result<PathBuf> {
    let d = normalizer.mean.len();
    tensors.insert("obs_norm.mean".into(), (vec![d], f32s(&normalizer.mean)));
    tensors.insert("obs_norm.var".into(), (vec![d], f32s(&normalizer.var)));
    let mut cfg = serde_json::json!({
        "kind": "ppo",
        "algo": algo,
        "task": task,
        "observation": spec.observation.names,
        "action": spec.action.names,
        "obs_dim": spec.observation.dim(),
        "action_dim": spec.action.dim(),
        "obs_norm_count": normalizer.count,
        "obs_norm_clip": normalizer.clip,
        "train": config,
    });
    super::policy::with_architecture(&mut cfg, &tensors);
    Ok(Checkpoint::save(dir, &tensors, &cfg, metrics)?)
}

/// Reads a checkpoint written by [`save`], checking every tensor against the nets its
/// config describes.
pub fn load(dir: &Path) -> Result<LoadedPpo> {
    let mut c = Checkpoint::load(dir)?;
    if c.config.get("kind").and_then(|k| k.as_str()) != Some("ppo") {
        bail!(
            "{} is not a policy-gradient checkpoint (config.json kind != ppo)",
            dir.display()
        );
    }
    let config_json = c.config.clone();
    let field = |k: &str| {
        config_json
            .get(k)
            .with_context(|| format!("config.json: {k}"))
    };
    let task = field("task")?
        .as_str()
        .context("config.json: task")?
        .to_string();
    let obs_dim = field("obs_dim")?.as_u64().context("config.json: obs_dim")? as usize;
    let action_dim = field("action_dim")?
        .as_u64()
        .context("config.json: action_dim")? as usize;
    /// The settings that shape the nets, common to PPO and TRPO configs.
    #[derive(serde::Deserialize)]
    struct NetShape {
        hidden: Vec<usize>,
        activation: Activation,
        init_log_std: f64,
    }
    let train = field("train")?.clone();
    let shape: NetShape = serde_json::from_value(train.clone())
        .context("config.json: train (hidden, activation, init_log_std)")?;
    let algo = config_json
        .get("algo")
        .and_then(|a| a.as_str())
        .unwrap_or("ppo")
        .to_string();
    let count = field("obs_norm_count")?.as_f64().unwrap_or(1.0);
    let clip = field("obs_norm_clip")?.as_f64().unwrap_or(10.0);
    let mut norm_part = |name: &str| -> Result<Vec<f64>> {
        let (shape, v) = c
            .tensors
            .remove(name)
            .with_context(|| format!("{}: missing tensor '{name}'", dir.display()))?;
        if shape != [obs_dim] {
            bail!(
                "{}: tensor '{name}' has shape {shape:?}, expected [{obs_dim}]",
                dir.display()
            );
        }
        Ok(v.into_iter().map(f64::from).collect())
    };
    let normalizer = ObsNormalizer {
        mean: norm_part("obs_norm.mean")?,
        var: norm_part("obs_norm.var")?,
        count,
        clip,
    };
    let device = Backend::Flex.device()?;
    let fresh = ActorCritic::new(
        obs_dim,
        action_dim,
        &shape.hidden,
        shape.activation,
        shape.init_log_std,
        &device,
    );
    if c.config.get("exported").and_then(|e| e.as_str()) == Some("policy") {
        // A policy-only export: the value net is not needed to act; keep a fresh one.
        for (name, t) in closedloop_nets::named_tensors(&fresh)? {
            if name.starts_with("value.") {
                c.tensors.entry(name).or_insert(t);
            }
        }
    }
    let model =
        load_named(fresh, &c.tensors).with_context(|| format!("loading {}", dir.display()))?;
    Ok(LoadedPpo {
        task,
        algo,
        train,
        model,
        normalizer,
    })
}
