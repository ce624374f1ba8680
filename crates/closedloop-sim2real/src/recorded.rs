//! Recorded "real" rollouts: a LeRobot v3.0 dataset checked against any MJCF scene — the
//! gap diagnosis' input contract, and what SimOpt's [`crate::DatasetReality`] replays.
//!
//! - `action` holds the command of every actuator (`ctrl:<actuator>`), held for one frame;
//! - `observation.state` (and optionally `observation.environment_state`) are probe names
//!   of the scene (`qpos:`, `qvel:`, `sensor:`, `body:…:x|y|z`, `site:…:x|y|z`);
//! - `fps` is the control rate and must be a whole number of simulator steps per frame;
//! - an episode starts at rest at its first observed joint positions unless its row of the
//!   episode table carries full `initial_qpos` / `initial_qvel` lists.
//!
//! What it does not do: resample, interpolate or repair data — a NaN frame is an error.

use crate::Sim2RealError;
use closedloop_data::Dataset;
use closedloop_sim::Scene;
use closedloop_sim::probe::{self, ObjKind, Probe};
use std::path::Path;

/// One recorded episode.
#[derive(Debug, Clone, PartialEq)]
pub struct RealEpisode {
    /// Index in the dataset.
    pub index: usize,
    /// Observations per frame, in [`RealData::names`] order.
    pub obs: Vec<Vec<f64>>,
    /// Commands per frame, in the scene's actuator order.
    pub actions: Vec<Vec<f64>>,
    /// The full initial joint positions, if the dataset gives them.
    pub initial_qpos: Option<Vec<f64>>,
    /// The full initial joint velocities, if the dataset gives them.
    pub initial_qvel: Option<Vec<f64>>,
    /// Where the re-simulation's anchors are read from instead of `obs` (same shape): a
    /// bootstrap recording scores synthetic frames while anchoring on the real ones plus
    /// fresh noise, or, where anchors are built from past frames (position-only
    /// velocities, delayed sensors), on each segment's simulated lead-in, so that they see
    /// no seams between synthetic segments. `None` for real data.
    pub anchor_obs: Option<Vec<Vec<f64>>>,
}

/// A checked dataset.
#[derive(Debug, Clone)]
pub struct RealData {
    /// The dataset folder, for messages.
    pub label: String,
    /// Observed probe names, in dataset column order.
    pub names: Vec<String>,
    /// Control rate (Hz).
    pub fps: f64,
    /// Simulator steps per frame.
    pub frame_skip: usize,
    /// The episodes.
    pub episodes: Vec<RealEpisode>,
}

fn feature_names(ds: &Dataset, key: &str) -> Vec<String> {
    ds.info
        .features
        .get(key)
        .and_then(|f| f.names.clone())
        .unwrap_or_default()
}

/// Simulator steps per frame for `fps` on a `timestep` s model, if whole.
pub fn frame_skip(fps: f64, timestep: f64) -> Option<usize> {
    let k = 1.0 / (fps * timestep);
    (k.is_finite() && k >= 0.5 && (k - k.round()).abs() < 1e-6 * k.max(1.0))
        .then_some(k.round() as usize)
}

impl RealData {
    /// Opens `root` and checks it against `scene` (see the module docs); `min_frames` is the
    /// shortest episode the analysis can use (e.g. the smoothing window).
    pub fn open(root: &Path, scene: &Scene, min_frames: usize) -> Result<Self, Sim2RealError> {
        let label = root.display().to_string();
        let bad = |reason: String| Sim2RealError::Reality {
            reality: label.clone(),
            reason,
        };
        let ds = Dataset::open(root)?;
        let model = &scene.model;
        let fps = f64::from(ds.info.fps);
        let timestep = model.opt().timestep;
        let frame_skip = frame_skip(fps, timestep).ok_or_else(|| {
            bad(format!(
                "recorded at {fps} fps, which is not a whole number of the scene's {timestep} s steps"
            ))
        })?;
        let keys = ["observation.state", "observation.environment_state"];
        let names: Vec<String> = keys.iter().flat_map(|k| feature_names(&ds, k)).collect();
        if names.is_empty() {
            return Err(bad("no named observation.state features".into()));
        }
        let unknown: Vec<&String> = names
            .iter()
            .filter(|n| Probe::parse(model, n).is_err() || n.starts_with("ctrl:"))
            .collect();
        if !unknown.is_empty() {
            return Err(bad(format!(
                "observation names the scene {} lacks: {unknown:?}",
                scene.name
            )));
        }
        let act_names = feature_names(&ds, "action");
        let nu = model.ffi().nu as usize;
        let actuators = probe::names(model, ObjKind::Actuator);
        if actuators.len() < nu {
            return Err(bad(format!(
                "scene {} has {} unnamed actuator(s), whose commands a dataset cannot name",
                scene.name,
                nu - actuators.len()
            )));
        }
        let order: Vec<usize> = actuators
            .iter()
            .map(|a| {
                let want = format!("ctrl:{a}");
                act_names.iter().position(|n| *n == want).ok_or_else(|| {
                    bad(format!(
                        "actuator '{a}' of scene {} has no recorded command (action names: {act_names:?})",
                        scene.name
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
        let extra: Vec<&String> = act_names
            .iter()
            .filter(|n| !actuators.iter().any(|a| **n == format!("ctrl:{a}")))
            .collect();
        if !extra.is_empty() {
            return Err(bad(format!(
                "action names the scene {} lacks: {extra:?}",
                scene.name
            )));
        }
        let (nq, nv) = (model.ffi().nq as usize, model.ffi().nv as usize);
        let mut episodes = Vec::with_capacity(ds.episodes.len());
        for (e, meta) in ds.episodes.iter().enumerate() {
            let rows = ds
                .episode_rows(e)
                .ok_or_else(|| bad(format!("episode {} has no rows", meta.index)))?;
            if rows.len() < min_frames {
                return Err(bad(format!(
                    "episode {} has {} frames, fewer than the {min_frames} the analysis needs",
                    meta.index,
                    rows.len()
                )));
            }
            let mut obs = Vec::with_capacity(rows.len());
            let mut actions = Vec::with_capacity(rows.len());
            for (f, i) in rows.enumerate() {
                let mut o = Vec::with_capacity(names.len());
                for k in keys {
                    if let Some(c) = ds.column(k) {
                        o.extend_from_slice(c.float_row(i).unwrap_or(&[]));
                    }
                }
                if let Some(k) = o.iter().position(|v| !v.is_finite()) {
                    return Err(bad(format!(
                        "episode {} frame {f}: observation '{}' is {}",
                        meta.index, names[k], o[k]
                    )));
                }
                let a = ds
                    .column("action")
                    .and_then(|c| c.float_row(i))
                    .ok_or_else(|| bad(format!("episode {} frame {f}: no action", meta.index)))?;
                let a: Vec<f64> = order.iter().map(|&k| a[k]).collect();
                if let Some(k) = a.iter().position(|v| !v.is_finite()) {
                    return Err(bad(format!(
                        "episode {} frame {f}: command '{}' is {}",
                        meta.index, act_names[order[k]], a[k]
                    )));
                }
                obs.push(o);
                actions.push(a);
            }
            let full = |key: &str, n: usize| -> Result<Option<Vec<f64>>, Sim2RealError> {
                match meta.float_lists.get(key) {
                    None => Ok(None),
                    Some(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => {
                        Ok(Some(v.clone()))
                    }
                    Some(v) => Err(bad(format!(
                        "episode {}: {key} has {} finite values of the {n} the scene needs",
                        meta.index,
                        v.iter().filter(|x| x.is_finite()).count()
                    ))),
                }
            };
            episodes.push(RealEpisode {
                index: meta.index,
                obs,
                actions,
                initial_qpos: full("initial_qpos", nq)?,
                initial_qvel: full("initial_qvel", nv)?,
                anchor_obs: None,
            });
        }
        Ok(Self {
            label,
            names,
            fps,
            frame_skip,
            episodes,
        })
    }
}
