//! Multi-view sequences as LeRobot datasets: one dataset per split (`<out>/train`,
//! `<out>/val`, `<out>/test`), one episode per sequence, task string `<kind>/<actor>`
//! (`pour/human`). Frame features: `observation.images.<view>` for every view,
//! `observation.palm` (the acting embodiment's commanded palm pose), `observation.state`
//! (the robot's joints), `label.<attribute>` (Table 5.3, integers) and `key_frame`
//! (0 = none, 1–4 = the alignment events in order). `meta/tcn.json` records the views,
//! the frame rate, and per sequence its spec, appearance and key frames.

use crate::TcnError;
use crate::generate::{KeyFrames, RenderConfig, RenderedSequence, SequenceSpec};
use closedloop_data::atomic::write_file;
use closedloop_data::{DatasetWriter, Dtype, Feature, FeatureValue};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The attribute label columns, in Table 5.3's order, with their class counts.
pub const ATTRIBUTES: [(&str, usize); 5] = [
    ("label.hand_contact", 2),
    ("label.within_pouring_distance", 2),
    ("label.angle_class", 4),
    ("label.flowing", 2),
    ("label.recipient_has_beads", 2),
];

/// The name of the side file under `meta/`.
pub const SIDE_FILE: &str = "tcn.json";

/// One sequence's entry in `meta/tcn.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceRecord {
    /// What was rendered.
    pub spec: SequenceSpec,
    /// Appearance overrides (text form).
    pub appearance: Vec<String>,
    /// Alignment events, when present.
    pub key_frames: Option<KeyFrames>,
    /// Beads in the recipient at the last frame.
    pub beads_transferred: usize,
}

/// `meta/tcn.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SideFile {
    /// Camera names, one view each, in feature order.
    pub views: Vec<String>,
    /// Recorded frames per second.
    pub fps: u32,
    /// Per episode.
    pub sequences: Vec<SequenceRecord>,
}

fn image_feature(view: &str) -> String {
    format!("observation.images.{view}")
}

/// Writes `sequences` as one dataset at `root`.
pub fn write_split(
    root: &Path,
    sequences: &[RenderedSequence],
    config: &RenderConfig,
    overwrite: bool,
) -> Result<PathBuf, TcnError> {
    let fps = (20 / config.stride.max(1)) as u32;
    let mut features = BTreeMap::new();
    for v in &config.views {
        features.insert(
            image_feature(v),
            Feature::image(config.height, config.width),
        );
    }
    let axes = |p: &str| ["x", "y", "z", "roll"].map(|a| format!("{p}{a}")).to_vec();
    features.insert("observation.palm".into(), Feature::vector(axes("palm.")));
    features.insert("observation.state".into(), Feature::vector(axes("robot_")));
    for (name, _) in ATTRIBUTES {
        features.insert(name.into(), Feature::scalar(Dtype::Int64));
    }
    features.insert("label.in_recipient".into(), Feature::scalar(Dtype::Int64));
    features.insert("key_frame".into(), Feature::scalar(Dtype::Int64));
    let mut w = DatasetWriter::create(root, fps, Some("pour_v1".into()), features, overwrite)?;
    let names: Vec<String> = config.views.iter().map(|v| image_feature(v)).collect();
    let mut records = Vec::new();
    for seq in sequences {
        let task = format!("{}/{}", seq.spec.kind.label(), actor_label(seq));
        let keys = seq.key_frames.map(|k| k.as_array());
        for f in 0..seq.labels.len() {
            let l = &seq.labels[f];
            let ints = [
                i64::from(l.hand_contact),
                i64::from(l.within_pouring_distance),
                i64::from(l.angle_class),
                i64::from(l.flowing),
                i64::from(l.recipient_has_beads),
                l.in_recipient as i64,
                keys.and_then(|k| k.iter().position(|&x| x == f))
                    .map_or(0, |i| i as i64 + 1),
            ];
            let mut values: Vec<(&str, FeatureValue<'_>)> = names
                .iter()
                .zip(&seq.views)
                .map(|(n, frames)| {
                    (
                        n.as_str(),
                        FeatureValue::Rgb {
                            width: config.width,
                            height: config.height,
                            data: &frames[f],
                        },
                    )
                })
                .collect();
            values.push(("observation.palm", FeatureValue::Floats(&seq.palm[f])));
            values.push(("observation.state", FeatureValue::Floats(&seq.robot_q[f])));
            for (i, (name, _)) in ATTRIBUTES.iter().enumerate() {
                values.push((name, FeatureValue::Ints(std::slice::from_ref(&ints[i]))));
            }
            values.push(("label.in_recipient", FeatureValue::Ints(&ints[5..6])));
            values.push(("key_frame", FeatureValue::Ints(&ints[6..7])));
            w.add_frame(&values, &task)?;
        }
        w.end_episode()?;
        records.push(SequenceRecord {
            spec: seq.spec,
            appearance: seq.appearance.clone(),
            key_frames: seq.key_frames,
            beads_transferred: seq.labels.last().map_or(0, |l| l.in_recipient),
        });
    }
    let out = w.finish()?;
    let side = SideFile {
        views: config.views.clone(),
        fps,
        sequences: records,
    };
    write_file(
        &out.join("meta").join(SIDE_FILE),
        serde_json::to_string_pretty(&side)?.as_bytes(),
    )?;
    Ok(out)
}

fn actor_label(seq: &RenderedSequence) -> &'static str {
    match seq.spec.actor {
        closedloop_sim::task::PourActor::Human => "human",
        closedloop_sim::task::PourActor::Robot => "robot",
    }
}
