//! Writing a LeRobot v3.0 dataset frame by frame. The dataset is assembled in a temporary
//! sibling folder and renamed into place by [`DatasetWriter::finish`]; an error or an early
//! drop leaves no dataset behind. All frames go to one data file (`file-000`), which suits
//! the dataset sizes this project records; splitting at `data_files_size_in_mb` is not done.

use super::columns::{Column, arrow_field, to_arrow};
use super::info::{CODEBASE_VERSION, DatasetInfo, Dtype, Feature, STANDARD_FEATURES};
use super::stats::StatsAcc;
use super::{meta, tables};
use crate::DataError;
use crate::atomic::{AtomicDir, write_file};
use arrow::array::{ArrayRef, RecordBatch};
use arrow::datatypes::Schema;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One feature's value in one frame.
#[derive(Debug, Clone, Copy)]
pub enum FeatureValue<'a> {
    /// Float values (stored as the feature's float dtype).
    Floats(&'a [f64]),
    /// Integer values.
    Ints(&'a [i64]),
    /// Boolean values.
    Bools(&'a [bool]),
    /// An RGB image, `height × width × 3` bytes, PNG-encoded by the writer.
    Rgb {
        /// Width in pixels.
        width: usize,
        /// Height in pixels.
        height: usize,
        /// Interleaved RGB bytes, rows top to bottom.
        data: &'a [u8],
    },
}

/// What the writer keeps of a finished episode.
pub(super) struct EpisodeRecord {
    pub(super) task: usize,
    pub(super) length: usize,
    pub(super) from: usize,
    pub(super) stats: BTreeMap<String, StatsAcc>,
}

/// Builds a dataset; see the module docs.
pub struct DatasetWriter {
    dir: AtomicDir,
    info: DatasetInfo,
    columns: BTreeMap<String, Column>,
    stats: BTreeMap<String, StatsAcc>,
    episode_stats: BTreeMap<String, StatsAcc>,
    episodes: Vec<EpisodeRecord>,
    tasks: Vec<String>,
    frame_in_episode: usize,
    task_of_episode: Option<usize>,
}

fn empty_column(f: &Feature) -> Column {
    match f.dtype {
        Dtype::Int64 => Column::Int {
            width: f.width(),
            values: vec![],
        },
        Dtype::Bool => Column::Bool {
            width: f.width(),
            values: vec![],
        },
        Dtype::Image => Column::Image(vec![]),
        _ => Column::Float {
            width: f.width(),
            values: vec![],
        },
    }
}

fn acc_for(f: &Feature) -> Option<StatsAcc> {
    match f.dtype {
        Dtype::Float32 | Dtype::Float64 | Dtype::Int64 | Dtype::Bool => {
            Some(StatsAcc::new(f.width(), false))
        }
        Dtype::Image => Some(StatsAcc::new(3, true)),
        _ => None,
    }
}

impl DatasetWriter {
    /// Starts a dataset at `root` with the given user features (the standard columns are
    /// added). `fps` is the control rate.
    pub fn create(
        root: &Path,
        fps: u32,
        robot_type: Option<String>,
        features: BTreeMap<String, Feature>,
        overwrite: bool,
    ) -> Result<Self, DataError> {
        if fps == 0 {
            return Err(DataError::Usage("fps must be positive".into()));
        }
        let mut all = features;
        for (name, f) in &all {
            if STANDARD_FEATURES.iter().any(|(s, _)| s == name) {
                return Err(DataError::Usage(format!(
                    "feature '{name}' is a standard column and is written by the writer"
                )));
            }
            if matches!(f.dtype, Dtype::Video | Dtype::String) {
                return Err(DataError::Usage(format!(
                    "feature '{name}': dtype {:?} is not supported",
                    f.dtype
                )));
            }
            if let Some(n) = &f.names
                && f.dtype != Dtype::Image
                && n.len() != f.width()
            {
                return Err(DataError::Usage(format!(
                    "feature '{name}': {} names for shape {:?}",
                    n.len(),
                    f.shape
                )));
            }
        }
        for (name, dtype) in STANDARD_FEATURES {
            all.insert(name.to_string(), Feature::scalar(dtype));
        }
        let info = DatasetInfo {
            codebase_version: CODEBASE_VERSION.into(),
            robot_type,
            total_episodes: 0,
            total_frames: 0,
            total_tasks: 0,
            chunks_size: 1000,
            data_files_size_in_mb: 100.0,
            video_files_size_in_mb: 500.0,
            fps,
            splits: BTreeMap::new(),
            data_path: "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet".into(),
            video_path: None,
            features: all,
        };
        let columns = info
            .features
            .iter()
            .map(|(k, f)| (k.clone(), empty_column(f)))
            .collect();
        let stats: BTreeMap<String, StatsAcc> = info
            .features
            .iter()
            .filter_map(|(k, f)| acc_for(f).map(|a| (k.clone(), a)))
            .collect();
        Ok(Self {
            dir: AtomicDir::create(root, overwrite)?,
            episode_stats: stats.clone(),
            stats,
            info,
            columns,
            episodes: vec![],
            tasks: vec![],
            frame_in_episode: 0,
            task_of_episode: None,
        })
    }

    /// The dataset's info as it stands.
    pub fn info(&self) -> &DatasetInfo {
        &self.info
    }

    fn push(&mut self, name: &str, value: FeatureValue<'_>) -> Result<(), DataError> {
        let feature = self
            .info
            .features
            .get(name)
            .ok_or_else(|| DataError::Usage(format!("unknown feature '{name}'")))?
            .clone();
        let bad = |m: String| DataError::Usage(format!("feature '{name}': {m}"));
        let col = self
            .columns
            .get_mut(name)
            .ok_or_else(|| bad("no column".into()))?;
        let width = feature.width();
        match (value, col) {
            (FeatureValue::Floats(v), Column::Float { values, .. }) => {
                if v.len() != width {
                    return Err(bad(format!(
                        "{} values, shape {:?}",
                        v.len(),
                        feature.shape
                    )));
                }
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    return Err(bad(format!(
                        "value {i} is {} at frame {} of episode {}",
                        v[i],
                        self.frame_in_episode,
                        self.episodes.len()
                    )));
                }
                values.extend_from_slice(v);
                for acc in [self.stats.get_mut(name), self.episode_stats.get_mut(name)]
                    .into_iter()
                    .flatten()
                {
                    acc.push(v);
                }
            }
            (FeatureValue::Ints(v), Column::Int { values, .. }) if v.len() == width => {
                values.extend_from_slice(v);
                let f: Vec<f64> = v.iter().map(|x| *x as f64).collect();
                for acc in [self.stats.get_mut(name), self.episode_stats.get_mut(name)]
                    .into_iter()
                    .flatten()
                {
                    acc.push(&f);
                }
            }
            (FeatureValue::Bools(v), Column::Bool { values, .. }) if v.len() == width => {
                values.extend_from_slice(v);
                let f: Vec<f64> = v.iter().map(|x| f64::from(u8::from(*x))).collect();
                for acc in [self.stats.get_mut(name), self.episode_stats.get_mut(name)]
                    .into_iter()
                    .flatten()
                {
                    acc.push(&f);
                }
            }
            (
                FeatureValue::Rgb {
                    width: w,
                    height: h,
                    data,
                },
                Column::Image(images),
            ) => {
                if feature.shape != [h, w, 3] || data.len() != w * h * 3 {
                    return Err(bad(format!(
                        "image {w}x{h} ({} bytes), declared shape {:?}",
                        data.len(),
                        feature.shape
                    )));
                }
                images.push(encode_png(w, h, data)?);
                for acc in [self.stats.get_mut(name), self.episode_stats.get_mut(name)]
                    .into_iter()
                    .flatten()
                {
                    acc.push_rgb(data);
                }
            }
            _ => return Err(bad("value kind or length does not match the feature".into())),
        }
        Ok(())
    }

    /// Adds one frame of the current episode; every user feature must be given once.
    pub fn add_frame(
        &mut self,
        values: &[(&str, FeatureValue<'_>)],
        task: &str,
    ) -> Result<(), DataError> {
        let users = self.info.user_features().count();
        if values.len() != users {
            let given: Vec<&str> = values.iter().map(|(k, _)| *k).collect();
            let need: Vec<&String> = self.info.user_features().map(|(k, _)| k).collect();
            return Err(DataError::Usage(format!(
                "frame gives {given:?}, the dataset's features are {need:?}"
            )));
        }
        let task_index = match self.tasks.iter().position(|t| t == task) {
            Some(i) => i,
            None => {
                self.tasks.push(task.to_string());
                self.tasks.len() - 1
            }
        };
        if *self.task_of_episode.get_or_insert(task_index) != task_index {
            return Err(DataError::Usage("one episode must have one task".into()));
        }
        for (k, v) in values {
            self.push(k, *v)?;
        }
        let (ep, fi, idx) = (
            self.episodes.len() as i64,
            self.frame_in_episode as i64,
            self.info.total_frames as i64,
        );
        self.push(
            "timestamp",
            FeatureValue::Floats(&[fi as f64 / self.info.fps as f64]),
        )?;
        self.push("frame_index", FeatureValue::Ints(&[fi]))?;
        self.push("episode_index", FeatureValue::Ints(&[ep]))?;
        self.push("index", FeatureValue::Ints(&[idx]))?;
        self.push("task_index", FeatureValue::Ints(&[task_index as i64]))?;
        self.frame_in_episode += 1;
        self.info.total_frames += 1;
        Ok(())
    }

    /// Closes the current episode.
    pub fn end_episode(&mut self) -> Result<(), DataError> {
        if self.frame_in_episode == 0 {
            return Err(DataError::Usage("end_episode on an empty episode".into()));
        }
        let fresh: BTreeMap<String, StatsAcc> = self
            .info
            .features
            .iter()
            .filter_map(|(k, f)| acc_for(f).map(|a| (k.clone(), a)))
            .collect();
        self.episodes.push(EpisodeRecord {
            task: self.task_of_episode.take().unwrap_or(0),
            length: self.frame_in_episode,
            from: self.info.total_frames - self.frame_in_episode,
            stats: std::mem::replace(&mut self.episode_stats, fresh),
        });
        self.frame_in_episode = 0;
        Ok(())
    }

    /// Writes the parquet files and metadata and moves the dataset into place.
    pub fn finish(mut self) -> Result<PathBuf, DataError> {
        if self.frame_in_episode > 0 {
            self.end_episode()?;
        }
        if self.episodes.is_empty() {
            return Err(DataError::Usage(
                "a dataset needs at least one episode".into(),
            ));
        }
        self.info.total_episodes = self.episodes.len();
        self.info.total_tasks = self.tasks.len();
        self.info
            .splits
            .insert("train".into(), format!("0:{}", self.episodes.len()));
        let root = self.dir.path().to_path_buf();

        // data/chunk-000/file-000.parquet
        let mut fields = Vec::new();
        let mut arrays: Vec<ArrayRef> = Vec::new();
        for (name, f) in &self.info.features {
            fields.push(arrow_field(name, f)?);
            arrays.push(to_arrow(name, f, &self.columns[name])?);
        }
        let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
            .map_err(|e| DataError::Usage(e.to_string()))?;
        tables::write(
            &root.join(self.info.data_file(0, 0)),
            &batch,
            &[("huggingface", meta::hf_metadata(&self.info))],
        )?;

        meta::write_episodes(
            &root,
            &self.info,
            &self.episodes,
            &self.tasks,
            self.stats.keys(),
        )?;
        meta::write_tasks(&root, &self.tasks)?;
        let stats: serde_json::Map<String, serde_json::Value> = self
            .stats
            .iter()
            .map(|(k, a)| (k.clone(), a.to_json()))
            .collect();
        let json = |v: &serde_json::Value| {
            serde_json::to_vec_pretty(v).map_err(|e| DataError::Usage(e.to_string()))
        };
        write_file(
            &root.join("meta/stats.json"),
            &json(&serde_json::Value::Object(stats))?,
        )?;
        write_file(
            &root.join("meta/info.json"),
            &json(&serde_json::to_value(&self.info).map_err(|e| DataError::Usage(e.to_string()))?)?,
        )?;
        self.dir.commit()
    }
}

/// PNG-encodes an RGB image.
pub fn encode_png(width: usize, height: usize, rgb: &[u8]) -> Result<Vec<u8>, DataError> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Sub)
        .write_image(
            rgb,
            width as u32,
            height as u32,
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| DataError::Image(e.to_string()))?;
    Ok(out)
}
