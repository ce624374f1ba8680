//! `meta/info.json`: the dataset's features, frame rate, counts and path templates.

use crate::DataError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The LeRobot codebase version this crate writes.
pub const CODEBASE_VERSION: &str = "v3.0";

/// Columns every LeRobot frame has, with their dtypes.
pub const STANDARD_FEATURES: [(&str, Dtype); 5] = [
    ("timestamp", Dtype::Float32),
    ("frame_index", Dtype::Int64),
    ("episode_index", Dtype::Int64),
    ("index", Dtype::Int64),
    ("task_index", Dtype::Int64),
];

/// Element type of a feature.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Dtype {
    /// 32-bit float.
    Float32,
    /// 64-bit float.
    Float64,
    /// 64-bit signed integer.
    Int64,
    /// Boolean.
    Bool,
    /// PNG-encoded image (`struct<bytes, path>`).
    Image,
    /// A camera stored as MP4 video files (LeRobot's default for cameras; read through
    /// FFmpeg, see [`super::video`]).
    Video,
    /// UTF-8 string.
    String,
}

/// One feature: dtype, shape, and a name per dimension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Feature {
    /// Element type.
    pub dtype: Dtype,
    /// Shape per frame: `[n]` for vectors, `[height, width, 3]` for images.
    pub shape: Vec<usize>,
    /// Dimension names (`qpos:joint0`, ...) or, for images, `["height", "width", "channels"]`.
    /// LeRobot also writes a dict of lists (`{"motors": [...]}`); it is read as the lists'
    /// names in order.
    #[serde(default, deserialize_with = "names_list_or_dict")]
    pub names: Option<Vec<String>>,
    /// Extra information (LeRobot stores video codec details here).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub info: Option<serde_json::Value>,
}

impl Feature {
    /// A float32 vector feature with one name per dimension.
    pub fn vector(names: Vec<String>) -> Self {
        Self {
            dtype: Dtype::Float32,
            shape: vec![names.len()],
            names: Some(names),
            info: None,
        }
    }

    /// A scalar feature (shape `[1]`).
    pub fn scalar(dtype: Dtype) -> Self {
        Self {
            dtype,
            shape: vec![1],
            names: None,
            info: None,
        }
    }

    /// An RGB image feature of `height × width`.
    pub fn image(height: usize, width: usize) -> Self {
        Self {
            dtype: Dtype::Image,
            shape: vec![height, width, 3],
            names: Some(vec!["height".into(), "width".into(), "channels".into()]),
            info: None,
        }
    }

    /// Number of values per frame for non-image features.
    pub fn width(&self) -> usize {
        self.shape.iter().product::<usize>().max(1)
    }
}

/// The content of `meta/info.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DatasetInfo {
    /// `v3.0`.
    pub codebase_version: String,
    /// Free-form robot type (here: the scene name).
    pub robot_type: Option<String>,
    /// Number of episodes.
    pub total_episodes: usize,
    /// Number of frames.
    pub total_frames: usize,
    /// Number of distinct tasks.
    pub total_tasks: usize,
    /// Files per chunk folder.
    pub chunks_size: usize,
    /// Target size of a data file before a new one is started (LeRobot writes an integer or
    /// a float).
    #[serde(serialize_with = "whole_as_int")]
    pub data_files_size_in_mb: f64,
    /// Target size of a video file.
    #[serde(serialize_with = "whole_as_int")]
    pub video_files_size_in_mb: f64,
    /// Frames per second (the control rate).
    pub fps: u32,
    /// Named episode ranges, e.g. `{"train": "0:5"}`.
    pub splits: BTreeMap<String, String>,
    /// Template of data file paths.
    pub data_path: String,
    /// Template of video file paths (`videos/{video_key}/chunk-{chunk_index:03d}/...`);
    /// needed when a feature has `dtype: video`.
    pub video_path: Option<String>,
    /// Features by name.
    pub features: BTreeMap<String, Feature>,
}

impl DatasetInfo {
    /// Reads and parses `meta/info.json` under `root`.
    pub fn load(root: &Path) -> Result<Self, DataError> {
        let path = root.join("meta/info.json");
        if !root.is_dir() {
            return Err(DataError::Missing {
                what: "dataset folder",
                path: root.to_path_buf(),
            });
        }
        let text = super::paths::read_metadata(root, &path, "meta/info.json")?;
        serde_json::from_str(&text).map_err(|e| DataError::Json {
            path,
            message: e.to_string(),
        })
    }

    /// The data file of chunk `c`, file `f`, relative to the root.
    pub fn data_file(&self, chunk: usize, file: usize) -> String {
        self.data_path
            .replace("{chunk_index:03d}", &format!("{chunk:03}"))
            .replace("{file_index:03d}", &format!("{file:03}"))
    }

    /// The video file of feature `key`, chunk `c`, file `f`, relative to the root.
    pub fn video_file(&self, key: &str, chunk: usize, file: usize) -> Option<String> {
        self.video_path.as_ref().map(|t| {
            t.replace("{video_key}", key)
                .replace("{chunk_index:03d}", &format!("{chunk:03}"))
                .replace("{file_index:03d}", &format!("{file:03}"))
        })
    }

    /// Checks the header fields that everything else relies on: a positive frame rate and
    /// chunk size, well-formed `splits` within the episodes, and one name per dimension.
    pub fn check(&self, path: &Path) -> Result<(), DataError> {
        let bad = |message: String| DataError::Invalid {
            path: path.to_path_buf(),
            message,
        };
        if self.fps == 0 {
            return Err(bad("fps is 0: the frame rate must be positive".into()));
        }
        if self.chunks_size == 0 {
            return Err(bad(
                "chunks_size is 0: a chunk holds at least one file".into()
            ));
        }
        for (name, range) in &self.splits {
            let parsed = range.split_once(':').and_then(|(a, b)| {
                Some((
                    a.trim().parse::<usize>().ok()?,
                    b.trim().parse::<usize>().ok()?,
                ))
            });
            match parsed {
                Some((a, b)) if a <= b && b <= self.total_episodes => {}
                _ => {
                    return Err(bad(format!(
                        "split '{name}' is \"{range}\": expected \"start:end\" with 0 <= start <= \
                         end <= total_episodes ({})",
                        self.total_episodes
                    )));
                }
            }
        }
        for (name, f) in &self.features {
            if f.shape.is_empty() || f.shape.contains(&0) {
                return Err(bad(format!("feature '{name}' has shape {:?}", f.shape)));
            }
            if matches!(f.dtype, Dtype::Image | Dtype::Video) {
                if f.shape.len() != 3 || f.shape[2] != 3 {
                    return Err(bad(format!(
                        "feature '{name}': a camera's shape is [height, width, 3], found {:?}",
                        f.shape
                    )));
                }
                continue;
            }
            if let Some(names) = &f.names
                && names.len() != f.width()
            {
                return Err(bad(format!(
                    "feature '{name}' has {} name(s) for shape {:?} ({} values per frame)",
                    names.len(),
                    f.shape,
                    f.width()
                )));
            }
        }
        Ok(())
    }

    /// Non-standard features (everything but timestamp and the indices).
    pub fn user_features(&self) -> impl Iterator<Item = (&String, &Feature)> {
        self.features
            .iter()
            .filter(|(k, _)| !STANDARD_FEATURES.iter().any(|(s, _)| s == k))
    }
}

/// `names` as LeRobot writes them: null, a list of strings, or a dict of such lists.
fn names_list_or_dict<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<Vec<String>>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Names {
        List(Vec<String>),
        Dict(BTreeMap<String, Vec<String>>),
    }
    Ok(match Option::<Names>::deserialize(d)? {
        None => None,
        Some(Names::List(v)) => Some(v),
        Some(Names::Dict(m)) => Some(m.into_values().flatten().collect()),
    })
}

/// A size written as an integer when it is whole (as LeRobot writes its defaults).
fn whole_as_int<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        s.serialize_i64(*v as i64)
    } else {
        s.serialize_f64(*v)
    }
}
