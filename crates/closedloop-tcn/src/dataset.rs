//! Multi-view sequences in memory, from the LeRobot datasets of [`crate::store`] or any
//! LeRobot dataset with image features (each image feature is a view; without
//! `meta/tcn.json` there are no key frames). Views of one sequence must have the same
//! length and frame rate, and every sequence of a set the same views, size and rate.

use crate::TcnError;
use crate::generate::{KeyFrames, SequenceSpec};
use crate::store::{ATTRIBUTES, SIDE_FILE, SideFile};
use closedloop_data::{Column, Dataset};
use rayon::prelude::*;
use std::path::Path;

/// One camera's frames of a sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewFrames {
    /// Camera name.
    pub camera: String,
    /// Frames per second.
    pub fps: u32,
    /// RGB bytes per frame (height × width × 3).
    pub frames: Vec<Vec<u8>>,
}

/// One sequence: synchronised views, and what is known about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Sequence {
    /// Episode index in its dataset.
    pub episode: usize,
    /// Spec, when the dataset recorded one.
    pub spec: Option<SequenceSpec>,
    /// Frames per second.
    pub fps: u32,
    /// `views[v][f]`: RGB bytes.
    pub views: Vec<Vec<Vec<u8>>>,
    /// Table 5.3 attributes per frame (classes, in [`ATTRIBUTES`] order), when labelled.
    pub labels: Option<Vec<[u8; 5]>>,
    /// Alignment events, when known.
    pub key_frames: Option<KeyFrames>,
    /// The acting embodiment's joints per frame (the robot's measured x, y, z, roll; the
    /// hand's palm pose in the same coordinates), when recorded.
    pub pose: Option<Vec<[f64; 4]>>,
}

impl Sequence {
    /// A sequence of synchronised views; an error when they differ in length or rate.
    pub fn from_views(episode: usize, views: Vec<ViewFrames>) -> Result<Self, TcnError> {
        let first = views
            .first()
            .ok_or_else(|| TcnError::Mismatch(format!("sequence {episode} has no views")))?;
        for v in &views[1..] {
            if v.fps != first.fps {
                return Err(TcnError::Mismatch(format!(
                    "sequence {episode}: view '{}' runs at {} fps and view '{}' at {} fps; \
                     synchronised views need one frame rate",
                    first.camera, first.fps, v.camera, v.fps
                )));
            }
            if v.frames.len() != first.frames.len() {
                return Err(TcnError::Mismatch(format!(
                    "sequence {episode}: view '{}' has {} frames and view '{}' {}; \
                     synchronised views need the same length",
                    first.camera,
                    first.frames.len(),
                    v.camera,
                    v.frames.len()
                )));
            }
        }
        Ok(Self {
            episode,
            spec: None,
            fps: first.fps,
            views: views.into_iter().map(|v| v.frames).collect(),
            labels: None,
            key_frames: None,
            pose: None,
        })
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.views.first().map_or(0, Vec::len)
    }

    /// Whether the sequence has no frames.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Sequences with common views, size and rate.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceSet {
    /// Camera names.
    pub views: Vec<String>,
    /// Frames per second.
    pub fps: u32,
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// The sequences.
    pub sequences: Vec<Sequence>,
}

fn decode(png: &[u8], width: usize, height: usize) -> Result<Vec<u8>, TcnError> {
    let img = image::load_from_memory(png)
        .map_err(|e| TcnError::Image(e.to_string()))?
        .to_rgb8();
    if img.width() as usize != width || img.height() as usize != height {
        return Err(TcnError::Image(format!(
            "a {}x{} frame in a {width}x{height} feature",
            img.width(),
            img.height()
        )));
    }
    Ok(img.into_raw())
}

impl SequenceSet {
    /// Loads a dataset.
    pub fn load(root: &Path) -> Result<Self, TcnError> {
        let ds = Dataset::open(root)?;
        let side_path = root.join("meta").join(SIDE_FILE);
        let side: Option<SideFile> = if side_path.exists() {
            Some(serde_json::from_slice(
                &std::fs::read(&side_path)
                    .map_err(|e| TcnError::Mismatch(format!("{}: {e}", side_path.display())))?,
            )?)
        } else {
            None
        };
        let mut views: Vec<String> = ds
            .info
            .features
            .iter()
            .filter(|(_, f)| f.dtype == closedloop_data::Dtype::Image)
            .filter_map(|(k, _)| k.strip_prefix("observation.images.").map(str::to_string))
            .collect();
        if let Some(s) = &side {
            views.clone_from(&s.views);
        }
        if views.is_empty() {
            return Err(TcnError::Mismatch(format!(
                "{} has no observation.images.<camera> features",
                root.display()
            )));
        }
        let shape = &ds.info.features[&format!("observation.images.{}", views[0])].shape;
        let (height, width) = (shape[0], shape[1]);
        let fps = ds.info.fps;
        let images: Vec<&Vec<Vec<u8>>> = views
            .iter()
            .map(
                |v| match ds.columns.get(&format!("observation.images.{v}")) {
                    Some(Column::Image(p)) => Ok(p),
                    _ => Err(TcnError::Mismatch(format!(
                        "{}: no image feature observation.images.{v}",
                        root.display()
                    ))),
                },
            )
            .collect::<Result<_, _>>()?;
        let ints = |name: &str| ds.columns.get(name).and_then(Column::ints);
        let labels: Option<Vec<&[i64]>> = ATTRIBUTES.iter().map(|(n, _)| ints(n)).collect();
        let mut sequences = Vec::new();
        for ep in &ds.episodes {
            let rows = ep.from..ep.to;
            let view_frames = views
                .iter()
                .zip(&images)
                .map(|(camera, pngs)| {
                    let frames = pngs[rows.clone()]
                        .par_iter()
                        .map(|p| decode(p, width, height))
                        .collect::<Result<Vec<_>, _>>()?;
                    Ok(ViewFrames {
                        camera: camera.clone(),
                        fps,
                        frames,
                    })
                })
                .collect::<Result<Vec<_>, TcnError>>()?;
            let mut seq = Sequence::from_views(ep.index, view_frames)?;
            if let Some(cols) = &labels {
                seq.labels = Some(
                    rows.clone()
                        .map(|r| [0, 1, 2, 3, 4].map(|a| cols[a][r].clamp(0, 255) as u8))
                        .collect(),
                );
            }
            if let Some(rec) = side.as_ref().and_then(|s| s.sequences.get(ep.index)) {
                seq.spec = Some(rec.spec);
                seq.key_frames = rec.key_frames;
                let col = match rec.spec.actor {
                    closedloop_sim::task::PourActor::Robot => "observation.state",
                    closedloop_sim::task::PourActor::Human => "observation.palm",
                };
                seq.pose = ds.columns.get(col).and_then(|c| {
                    rows.clone()
                        .map(|r| c.float_row(r).map(|v| [v[0], v[1], v[2], v[3]]))
                        .collect()
                });
            }
            sequences.push(seq);
        }
        Ok(Self {
            views,
            fps,
            width,
            height,
            sequences,
        })
    }

    /// The set of freshly rendered sequences (what [`crate::store::write_split`] would
    /// write and [`SequenceSet::load`] read back), without the disk round trip.
    pub fn from_rendered(
        sequences: Vec<crate::generate::RenderedSequence>,
        config: &crate::generate::RenderConfig,
    ) -> Result<Self, TcnError> {
        let fps = (20 / config.stride.max(1)) as u32;
        let mut out = Vec::with_capacity(sequences.len());
        for (i, r) in sequences.into_iter().enumerate() {
            let views = config
                .views
                .iter()
                .zip(r.views)
                .map(|(camera, frames)| ViewFrames {
                    camera: camera.clone(),
                    fps,
                    frames,
                })
                .collect();
            let mut seq = Sequence::from_views(i, views)?;
            seq.labels = Some(
                r.labels
                    .iter()
                    .map(|l| {
                        [
                            u8::from(l.hand_contact),
                            u8::from(l.within_pouring_distance),
                            l.angle_class,
                            u8::from(l.flowing),
                            u8::from(l.recipient_has_beads),
                        ]
                    })
                    .collect(),
            );
            seq.pose = Some(match r.spec.actor {
                closedloop_sim::task::PourActor::Robot => r.robot_q,
                closedloop_sim::task::PourActor::Human => r.palm,
            });
            seq.spec = Some(r.spec);
            seq.key_frames = r.key_frames;
            out.push(seq);
        }
        Ok(Self {
            views: config.views.clone(),
            fps,
            width: config.width,
            height: config.height,
            sequences: out,
        })
    }

    /// Loads several datasets as one set; they must agree on views, size and rate.
    pub fn load_all(roots: &[impl AsRef<Path>]) -> Result<Self, TcnError> {
        let mut out: Option<Self> = None;
        for root in roots {
            let set = Self::load(root.as_ref())?;
            match &mut out {
                None => out = Some(set),
                Some(o) => {
                    if (o.fps, o.width, o.height, &o.views)
                        != (set.fps, set.width, set.height, &set.views)
                    {
                        return Err(TcnError::Mismatch(format!(
                            "{} has views {:?} at {}x{}, {} fps; the first dataset {:?} at \
                             {}x{}, {} fps",
                            root.as_ref().display(),
                            set.views,
                            set.width,
                            set.height,
                            set.fps,
                            o.views,
                            o.width,
                            o.height,
                            o.fps
                        )));
                    }
                    o.sequences.extend(set.sequences);
                }
            }
        }
        out.ok_or_else(|| TcnError::Config("no dataset given".into()))
    }

    /// The attribute labels of every sequence, or an error naming what is missing.
    pub fn require_labels(&self) -> Result<(), TcnError> {
        match self.sequences.iter().find(|s| s.labels.is_none()) {
            Some(s) => Err(TcnError::Mismatch(format!(
                "sequence {} has no attribute labels ({}); the classification metric needs them",
                s.episode,
                ATTRIBUTES.map(|a| a.0).join(", ")
            ))),
            None => Ok(()),
        }
    }
}
