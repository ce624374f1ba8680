//! Demonstrations as a LeRobot v3 dataset (closedloop-data): `observation.state` and
//! `action` hold the shuffled pairs, and `demo.skill`, `demo.episode` and `demo.step` their
//! provenance, which only evaluation reads. All pairs form one LeRobot episode: after the
//! shuffle, consecutive frames are not a trajectory (the `demo.*` columns rebuild the
//! trajectories). Reading checks the widths against the task's and every column's
//! length, so a dataset recorded for another task is refused with both shapes named.

use crate::ImitationError;
use crate::batch::Pairs;
use crate::demos::Demonstrations;
use closedloop_core::EnvSpec;
use closedloop_data::{Column, Dataset, DatasetWriter, Dtype, Feature, FeatureValue};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const STATE: &str = "observation.state";
const ACTION: &str = "action";
const SKILL: &str = "demo.skill";
const EPISODE: &str = "demo.episode";
const STEP: &str = "demo.step";

fn data(e: closedloop_data::DataError) -> ImitationError {
    ImitationError::Data(e.to_string())
}

/// Writes `demos` of the task `spec` describes to `root` (atomically); returns the
/// dataset's folder.
pub fn write_demos(
    root: &Path,
    spec: &EnvSpec,
    demos: &Demonstrations,
    overwrite: bool,
) -> Result<PathBuf, ImitationError> {
    demos.check()?;
    demos
        .pairs
        .check("demonstrations", spec.observation.dim(), spec.action.dim())?;
    let fps = (1.0 / spec.dt_s).round().max(1.0) as u32;
    let mut features = BTreeMap::new();
    features.insert(
        STATE.into(),
        Feature::vector(spec.observation.names.clone()),
    );
    features.insert(ACTION.into(), Feature::vector(spec.action.names.clone()));
    for k in [SKILL, EPISODE, STEP] {
        features.insert(k.into(), Feature::scalar(Dtype::Int64));
    }
    let mut w = DatasetWriter::create(root, fps, Some(spec.name.clone()), features, overwrite)
        .map_err(data)?;
    let task = format!(
        "unlabelled demonstrations of {} skills of {}",
        demos.skills(),
        spec.name
    );
    for i in 0..demos.len() {
        let ints = |v: usize| [v as i64];
        let (s, e, t) = (
            ints(demos.skill[i]),
            ints(demos.episode[i]),
            ints(demos.step[i]),
        );
        w.add_frame(
            &[
                (STATE, FeatureValue::Floats(&demos.pairs.obs[i])),
                (ACTION, FeatureValue::Floats(&demos.pairs.actions[i])),
                (SKILL, FeatureValue::Ints(&s)),
                (EPISODE, FeatureValue::Ints(&e)),
                (STEP, FeatureValue::Ints(&t)),
            ],
            &task,
        )
        .map_err(data)?;
    }
    w.end_episode().map_err(data)?;
    w.finish().map_err(data)
}

fn floats(
    ds: &Dataset,
    name: &str,
    width: usize,
    what: &str,
) -> Result<Vec<Vec<f64>>, ImitationError> {
    match ds.column(name) {
        Some(Column::Float { width: w, values }) if *w == width => {
            Ok(values.chunks(width).map(<[f64]>::to_vec).collect())
        }
        Some(Column::Float { width: w, .. }) => Err(ImitationError::Mismatch(format!(
            "{}: {name} has {w} dimensions, the task's {what} {width}",
            ds.root.display()
        ))),
        _ => Err(ImitationError::Data(format!(
            "{}: no float column {name}",
            ds.root.display()
        ))),
    }
}

fn ints(ds: &Dataset, name: &str) -> Result<Vec<usize>, ImitationError> {
    ds.column(name)
        .and_then(Column::ints)
        .ok_or_else(|| {
            ImitationError::Data(format!("{}: no int column {name}", ds.root.display()))
        })?
        .iter()
        .map(|&v| {
            usize::try_from(v).map_err(|_| {
                ImitationError::Data(format!("{}: {name} holds {v}", ds.root.display()))
            })
        })
        .collect()
}

/// Reads demonstrations written by [`write_demos`] for a task of `obs_dim` states and
/// `action_dim` actions.
pub fn read_demos(
    root: &Path,
    obs_dim: usize,
    action_dim: usize,
) -> Result<Demonstrations, ImitationError> {
    let ds = Dataset::open(root).map_err(data)?;
    let demos = Demonstrations {
        pairs: Pairs {
            obs: floats(&ds, STATE, obs_dim, "states")?,
            actions: floats(&ds, ACTION, action_dim, "actions")?,
        },
        skill: ints(&ds, SKILL)?,
        episode: ints(&ds, EPISODE)?,
        step: ints(&ds, STEP)?,
    };
    demos.check()?;
    if demos.is_empty() {
        return Err(ImitationError::Data(format!(
            "{}: no demonstrations",
            root.display()
        )));
    }
    Ok(demos)
}
