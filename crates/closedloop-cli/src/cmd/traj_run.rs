//! What `train traj` and `eval` share: the resumable run state, the global policies the CLI
//! can build and the final checkpoint's layout (envs and conditions come from
//! `closedloop_repro::run`).
//!
//! Checkpoint tensors: `local.<m>.K` [T,du,dx], `local.<m>.k` [T,du], `local.<m>.C`
//! [T,du,du] per condition m, and for a linear global policy `policy.weight` [du,dx],
//! `policy.bias` [du], `policy.cov` [du,du]; for an MLP one `policy.net.layers.{k}.*`
//! (PyTorch layout) and `policy.cov`, with its full state also in config.json. `config.json` holds the task, the train config
//! and the conditions; `metrics.json` the last iteration's statistics.

use anyhow::{Context, Result, bail};
use closedloop_core::EnvSpec;
use closedloop_data::{Checkpoint, RunDir};
use closedloop_rl::global_policy::MlpGlobalPolicy;
use closedloop_traj::controller::row_major;
use closedloop_traj::policy::{GlobalPolicy, LinearPolicy};
use closedloop_traj::{Condition, Trainer, Tvlg};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A global policy the CLI knows how to build and save.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum PolicyState {
    /// π(x) = W x + b.
    Linear(LinearPolicy),
    /// An MLP mean (closedloop-rl, Burn).
    Mlp(MlpGlobalPolicy),
}

impl PolicyState {
    /// As the trait MDGPS trains.
    pub fn as_dyn(&mut self) -> &mut dyn GlobalPolicy {
        match self {
            PolicyState::Linear(p) => p,
            PolicyState::Mlp(p) => p,
        }
    }

    /// As the trait, read-only (evaluation).
    pub fn as_ref_dyn(&self) -> &dyn GlobalPolicy {
        match self {
            PolicyState::Linear(p) => p,
            PolicyState::Mlp(p) => p,
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            PolicyState::Linear(_) => "linear",
            PolicyState::Mlp(_) => "mlp",
        }
    }
}

/// Everything a killed run needs to resume.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunState {
    /// Scene name of the task.
    pub task: String,
    /// Trainer with its local policies and history.
    pub trainer: Trainer,
    /// The global policy, for schemes that train one.
    pub policy: Option<PolicyState>,
}

fn f32s(v: impl IntoIterator<Item = f64>) -> Vec<f32> {
    v.into_iter().map(|x| x as f32).collect()
}

/// Writes `final/` and returns its path.
pub fn save_final(run: &RunDir, state: &RunState, spec: &EnvSpec) -> Result<PathBuf> {
    let mut tensors = BTreeMap::new();
    for (m, l) in state.trainer.locals.iter().enumerate() {
        for (name, shape, values) in l.controller.to_arrays() {
            tensors.insert(format!("local.{m}.{name}"), (shape, f32s(values)));
        }
    }
    if let Some(PolicyState::Linear(p)) = &state.policy {
        let (du, dx) = p.weight.shape();
        tensors.insert(
            "policy.weight".into(),
            (vec![du, dx], f32s(row_major(&p.weight))),
        );
        tensors.insert(
            "policy.bias".into(),
            (vec![du], f32s(p.bias.iter().copied())),
        );
        tensors.insert("policy.cov".into(), (vec![du, du], f32s(row_major(&p.cov))));
    }
    if let Some(PolicyState::Mlp(p)) = &state.policy {
        for (name, t) in p.named_tensors() {
            tensors.insert(format!("policy.net.{name}"), t);
        }
        let du = p.du();
        tensors.insert(
            "policy.cov".into(),
            (vec![du, du], f32s(row_major(p.covariance()))),
        );
    }
    let config = serde_json::json!({
        "kind": "traj",
        "task": state.task,
        "observation": spec.observation.names,
        "action": spec.action.names,
        "horizon": state.trainer.horizon,
        "train": state.trainer.config,
        "conditions": state.trainer.conditions,
        "policy": state.policy.as_ref().map(PolicyState::kind),
        // The MLP's whole state (weights, input statistics, Σ_π) for `eval`.
        "mlp_policy": match &state.policy {
            Some(PolicyState::Mlp(p)) => serde_json::to_value(p)?,
            _ => serde_json::Value::Null,
        },
    });
    let metrics = serde_json::to_value(state.trainer.history.last())?;
    Ok(Checkpoint::save(
        &run.checkpoint("final"),
        &tensors,
        &config,
        &metrics,
    )?)
}

/// What `eval` needs from a saved checkpoint.
pub struct Loaded {
    /// Task scene name.
    pub task: String,
    /// Horizon.
    pub horizon: usize,
    /// Training conditions.
    pub conditions: Vec<Condition>,
    /// Local controllers, one per training condition.
    pub locals: Vec<Tvlg>,
    /// Global policy, if trained.
    pub policy: Option<PolicyState>,
}

fn tensor<'a>(c: &'a Checkpoint, name: &str) -> Result<&'a (Vec<usize>, Vec<f32>)> {
    c.tensors
        .get(name)
        .with_context(|| format!("checkpoint {} has no tensor '{name}'", c.dir.display()))
}

fn f64s(v: &[f32]) -> Vec<f64> {
    v.iter().map(|x| *x as f64).collect()
}

/// Loads a `train traj` checkpoint folder.
pub fn load_final(dir: &Path) -> Result<Loaded> {
    let c = Checkpoint::load(dir)?;
    if c.config.get("kind").and_then(|k| k.as_str()) != Some("traj") {
        bail!(
            "{} is not a trajectory-RL checkpoint (config.json kind != traj)",
            dir.display()
        );
    }
    let task = c.config["task"]
        .as_str()
        .context("config.json: task")?
        .to_string();
    let horizon = c.config["horizon"]
        .as_u64()
        .context("config.json: horizon")? as usize;
    let conditions: Vec<Condition> = serde_json::from_value(c.config["conditions"].clone())
        .context("config.json: conditions")?;
    let mut locals = Vec::with_capacity(conditions.len());
    for m in 0..conditions.len() {
        let (shape, k_gain) = tensor(&c, &format!("local.{m}.K"))?;
        let (_, k) = tensor(&c, &format!("local.{m}.k"))?;
        let (_, cov) = tensor(&c, &format!("local.{m}.C"))?;
        let (t, du, dx) = (shape[0], shape[1], shape[2]);
        locals.push(Tvlg::from_arrays(
            t,
            dx,
            du,
            &f64s(k_gain),
            &f64s(k),
            &f64s(cov),
        ));
    }
    let mlp = c.config.get("mlp_policy").filter(|v| !v.is_null());
    let policy = match c.tensors.get("policy.weight") {
        None if mlp.is_some() => Some(PolicyState::Mlp(
            serde_json::from_value(mlp.cloned().unwrap_or_default())
                .context("config.json: mlp_policy")?,
        )),
        None => None,
        Some((shape, w)) => {
            let (du, dx) = (shape[0], shape[1]);
            let mut p = LinearPolicy::new(dx, du, 1.0);
            p.weight = DMatrix::from_row_slice(du, dx, &f64s(w));
            p.bias = DVector::from_vec(f64s(&tensor(&c, "policy.bias")?.1));
            p.cov = DMatrix::from_row_slice(du, du, &f64s(&tensor(&c, "policy.cov")?.1));
            Some(PolicyState::Linear(p))
        }
    };
    Ok(Loaded {
        task,
        horizon,
        conditions,
        locals,
        policy,
    })
}
