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
    /// MP4 video (LeRobot's default for cameras; not supported here).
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
    /// Target size of a data file before a new one is started.
    pub data_files_size_in_mb: usize,
    /// Target size of a video file.
    pub video_files_size_in_mb: usize,
    /// Frames per second (the control rate).
    pub fps: u32,
    /// Named episode ranges, e.g. `{"train": "0:5"}`.
    pub splits: BTreeMap<String, String>,
    /// Template of data file paths.
    pub data_path: String,
    /// Template of video file paths (unused here).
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
        let text = std::fs::read_to_string(&path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => DataError::Missing {
                what: "meta/info.json",
                path: path.clone(),
            },
            _ => DataError::io(&path, e),
        })?;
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

    /// Non-standard features (everything but timestamp and the indices).
    pub fn user_features(&self) -> impl Iterator<Item = (&String, &Feature)> {
        self.features
            .iter()
            .filter(|(k, _)| !STANDARD_FEATURES.iter().any(|(s, _)| s == k))
    }
}
