//! Grasp trials as a LeRobot v3 dataset (the "BiGS"-like grasp set of Sec. 4.5.1), one
//! episode per trial holding its recorded window around the lift at 100 Hz:
//!
//! | feature | shape | |
//! |---|---|---|
//! | `observation.tactile` | 57 | electrodes `f1_e1 … f3_e19` (pad forces spread as the BioTac's, N) |
//! | `observation.state` | 13 | wrist force (N), torque (N m), finger angles (rad) |
//! | `grasp.pose` | 6 | the mount pose of the grasp (m, rad) |
//! | `grasp.held` | 1 | 1 when the object was still in the hand after the shake |
//! | `grasp.object` | 1 | index into [`GraspObject::ALL`]; the task string names it too |
//!
//! Reading checks every width and that each episode's grasp columns are constant.

use crate::TactileError;
use crate::features::GraspSequence;
use crate::hand::{FINGERS, GraspObject, MountPose, STATE_DIMS, STATE_NAMES};
use crate::image::ELECTRODES;
use closedloop_data::{Column, Dataset, DatasetWriter, Dtype, Feature, FeatureValue};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const TACTILE: &str = "observation.tactile";
const STATE: &str = "observation.state";
const POSE: &str = "grasp.pose";
const HELD: &str = "grasp.held";
const OBJECT: &str = "grasp.object";
/// Recorded frames per second.
pub const FPS: u32 = 100;

/// One grasp trial.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspTrial {
    /// The object grasped.
    pub object: GraspObject,
    /// The mount pose of the grasp.
    pub pose: MountPose,
    /// Whether the object survived the shake.
    pub held: bool,
    /// The recorded window.
    pub sequence: GraspSequence,
}

fn data(e: closedloop_data::DataError) -> TactileError {
    TactileError::Data(e.to_string())
}

/// Writes `trials` to `root` (atomically); returns the dataset's folder.
pub fn write_trials(
    root: &Path,
    trials: &[GraspTrial],
    overwrite: bool,
) -> Result<PathBuf, TactileError> {
    let electrodes = (1..=FINGERS)
        .flat_map(|f| (1..=ELECTRODES).map(move |e| format!("f{f}_e{e}")))
        .collect();
    let mut features = BTreeMap::new();
    features.insert(TACTILE.into(), Feature::vector(electrodes));
    features.insert(
        STATE.into(),
        Feature::vector(STATE_NAMES.iter().map(|s| s.to_string()).collect()),
    );
    features.insert(
        POSE.into(),
        Feature::vector(
            ["x", "y", "z", "roll", "pitch", "yaw"]
                .map(String::from)
                .to_vec(),
        ),
    );
    features.insert(HELD.into(), Feature::scalar(Dtype::Int64));
    features.insert(OBJECT.into(), Feature::scalar(Dtype::Int64));
    let mut w = DatasetWriter::create(
        root,
        FPS,
        Some(crate::hand::SCENE.into()),
        features,
        overwrite,
    )
    .map_err(data)?;
    for (i, t) in trials.iter().enumerate() {
        if t.sequence.is_empty() || t.sequence.state.len() != t.sequence.len() {
            return Err(TactileError::Shape(format!(
                "trial {i}: {} tactile and {} state frames",
                t.sequence.len(),
                t.sequence.state.len()
            )));
        }
        let task = format!("top grasp of the {}", t.object.name());
        let (held, object) = ([i64::from(t.held)], [object_index(t.object)]);
        for (tac, st) in t.sequence.tactile.iter().zip(&t.sequence.state) {
            w.add_frame(
                &[
                    (TACTILE, FeatureValue::Floats(tac)),
                    (STATE, FeatureValue::Floats(st)),
                    (POSE, FeatureValue::Floats(&t.pose)),
                    (HELD, FeatureValue::Ints(&held)),
                    (OBJECT, FeatureValue::Ints(&object)),
                ],
                &task,
            )
            .map_err(data)?;
        }
        w.end_episode().map_err(data)?;
    }
    w.finish().map_err(data)
}

fn object_index(o: GraspObject) -> i64 {
    GraspObject::ALL.iter().position(|x| *x == o).unwrap_or(0) as i64
}

fn floats<'a>(ds: &'a Dataset, name: &str, width: usize) -> Result<&'a [f64], TactileError> {
    match ds.column(name) {
        Some(Column::Float { width: w, values }) if *w == width => Ok(values),
        Some(Column::Float { width: w, .. }) => Err(TactileError::Shape(format!(
            "{}: {name} has {w} values per frame, a grasp trial {width}",
            ds.root.display()
        ))),
        _ => Err(TactileError::Data(format!(
            "{}: no float column {name} (not a grasp-trial dataset)",
            ds.root.display()
        ))),
    }
}

fn ints<'a>(ds: &'a Dataset, name: &str) -> Result<&'a [i64], TactileError> {
    ds.column(name).and_then(Column::ints).ok_or_else(|| {
        TactileError::Data(format!(
            "{}: no int column {name} (not a grasp-trial dataset)",
            ds.root.display()
        ))
    })
}

/// Reads the trials of a dataset written by [`write_trials`].
pub fn read_trials(root: &Path) -> Result<Vec<GraspTrial>, TactileError> {
    let ds = Dataset::open(root).map_err(data)?;
    let tactile = floats(&ds, TACTILE, FINGERS * ELECTRODES)?;
    let state = floats(&ds, STATE, STATE_DIMS)?;
    let pose = floats(&ds, POSE, 6)?;
    let (held, object) = (ints(&ds, HELD)?, ints(&ds, OBJECT)?);
    let tw = FINGERS * ELECTRODES;
    let mut out = Vec::with_capacity(ds.episodes.len());
    for ep in 0..ds.episodes.len() {
        let rows = ds.episode_rows(ep).unwrap_or(0..0);
        let first = rows.start;
        let bad = |what: &str| {
            TactileError::Data(format!(
                "{}: episode {ep}: {what} changes within the episode",
                ds.root.display()
            ))
        };
        if rows.is_empty() {
            return Err(TactileError::Data(format!(
                "{}: episode {ep} is empty",
                ds.root.display()
            )));
        }
        if rows.clone().any(|r| held[r] != held[first]) {
            return Err(bad(HELD));
        }
        if rows.clone().any(|r| object[r] != object[first]) {
            return Err(bad(OBJECT));
        }
        if rows
            .clone()
            .any(|r| pose[6 * r..6 * r + 6] != pose[6 * first..6 * first + 6])
        {
            return Err(bad(POSE));
        }
        let obj = usize::try_from(object[first])
            .ok()
            .and_then(|i| GraspObject::ALL.get(i).copied())
            .ok_or_else(|| {
                TactileError::Data(format!(
                    "{}: episode {ep}: object index {}",
                    ds.root.display(),
                    object[first]
                ))
            })?;
        out.push(GraspTrial {
            object: obj,
            pose: std::array::from_fn(|k| pose[6 * first + k]),
            held: held[first] != 0,
            sequence: GraspSequence {
                tactile: rows
                    .clone()
                    .map(|r| tactile[tw * r..tw * (r + 1)].to_vec())
                    .collect(),
                state: rows
                    .map(|r| state[STATE_DIMS * r..STATE_DIMS * (r + 1)].to_vec())
                    .collect(),
            },
        });
    }
    Ok(out)
}
