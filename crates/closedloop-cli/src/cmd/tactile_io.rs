//! The tactile commands' artefacts: JSON files written atomically, the policy file that
//! names the predictor whose components it reads, and object selection.

use anyhow::{Context, Result, bail};
use closedloop_data::atomic::write_file;
use closedloop_tactile::dataset::GraspTrial;
use closedloop_tactile::hand::GraspObject;
use closedloop_tactile::{GeneralPolicy, LinearRegrasp};
use serde::{Deserialize, Serialize, de::DeserializeOwned};
use std::path::{Path, PathBuf};

/// A regrasp policy on disk.
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum PolicyFile {
    /// An individual policy learned by REPS.
    Linear {
        /// The object it was learned on.
        object: String,
        /// The predictor whose components it reads.
        predictor: PathBuf,
        /// Δ = W φ.
        policy: LinearRegrasp,
        /// Mean reward of each update's regrasps.
        mean_reward: Vec<f64>,
    },
    /// The general policy.
    General {
        /// The network.
        policy: GeneralPolicy,
    },
}

/// Writes `value` as pretty JSON to `path` (atomically; parent folders created).
pub fn save_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
    }
    write_file(path, serde_json::to_string_pretty(value)?.as_bytes())?;
    Ok(())
}

/// Reads JSON from `path`.
pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).with_context(|| path.display().to_string())?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a valid file", path.display()))
}

/// Object names to objects.
pub fn parse_objects(names: &[String]) -> Result<Vec<GraspObject>> {
    names
        .iter()
        .map(|n| {
            GraspObject::parse(n)
                .with_context(|| format!("unknown object '{n}' (cylinder, box, ball or novel)"))
        })
        .collect()
}

/// The trials of `objects` (all trials when empty); an object without trials is an error.
pub fn object_trials<'a>(
    trials: &'a [GraspTrial],
    objects: &[String],
) -> Result<Vec<&'a GraspTrial>> {
    if objects.is_empty() {
        return Ok(trials.iter().collect());
    }
    let want = parse_objects(objects)?;
    let out: Vec<&GraspTrial> = trials.iter().filter(|t| want.contains(&t.object)).collect();
    if let Some(o) = want.iter().find(|o| !out.iter().any(|t| t.object == **o)) {
        bail!("the dataset has no grasps of the {}", o.name());
    }
    Ok(out)
}
