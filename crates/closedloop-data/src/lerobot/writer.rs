//! Writing a LeRobot v3.0 dataset frame by frame. The dataset is assembled in a temporary
//! sibling folder and renamed into place by [`DatasetWriter::finish`]; an error or an early
//! drop leaves no dataset behind. All frames go to one data file (`file-000`), which suits
//! the dataset sizes this project records; splitting at `data_files_size_in_mb` is not done.

use super::columns::{Column, arrow_field, to_arrow};
use super::info::{CODEBASE_VERSION, DatasetInfo, Dtype, Feature, STANDARD_FEATURES};
use super::stats::StatsAcc;
use super::tables;
use crate::DataError;
use crate::atomic::{AtomicDir, write_file};
use arrow::array::{ArrayRef, Int64Array, ListArray, RecordBatch, StringArray};
use arrow::datatypes::{DataType, Field, Float64Type, Schema};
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

struct EpisodeRecord {
    task: usize,
    length: usize,
    from: usize,
    stats: BTreeMap<String, StatsAcc>,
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
        Dtype::Float32 | Dtype::Float64 | Dtype::Int64 => Some(StatsAcc::new(f.width(), false)),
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
            if let Some(n) = &f.names {
                if f.dtype != Dtype::Image && n.len() != f.width() {
                    return Err(DataError::Usage(format!(
                        "feature '{name}': {} names for shape {:?}",
                        n.len(),
                        f.shape
                    )));
                }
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
            data_files_size_in_mb: 100,
            video_files_size_in_mb: 500,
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
                values.extend_from_slice(v)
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
            &[("huggingface", hf_metadata(&self.info))],
        )?;

        self.write_episodes(&root)?;
        self.write_tasks(&root)?;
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

    fn write_episodes(&self, root: &Path) -> Result<(), DataError> {
        let n = self.episodes.len();
        let int = |f: &dyn Fn(usize, &EpisodeRecord) -> i64| -> ArrayRef {
            Arc::new(Int64Array::from(
                self.episodes
                    .iter()
                    .enumerate()
                    .map(|(i, e)| f(i, e))
                    .collect::<Vec<_>>(),
            ))
        };
        let task_lists: ArrayRef = {
            let values = StringArray::from(
                self.episodes
                    .iter()
                    .map(|e| self.tasks[e.task].as_str())
                    .collect::<Vec<_>>(),
            );
            let offsets = arrow::buffer::OffsetBuffer::from_lengths(std::iter::repeat_n(1, n));
            Arc::new(ListArray::new(
                Arc::new(Field::new("item", DataType::Utf8, true)),
                offsets,
                Arc::new(values),
                None,
            ))
        };
        let mut cols: Vec<(String, ArrayRef)> = vec![
            ("episode_index".into(), int(&|i, _| i as i64)),
            ("tasks".into(), task_lists),
            ("length".into(), int(&|_, e| e.length as i64)),
            ("data/chunk_index".into(), int(&|_, _| 0)),
            ("data/file_index".into(), int(&|_, _| 0)),
            ("dataset_from_index".into(), int(&|_, e| e.from as i64)),
            (
                "dataset_to_index".into(),
                int(&|_, e| (e.from + e.length) as i64),
            ),
            ("meta/episodes/chunk_index".into(), int(&|_, _| 0)),
            ("meta/episodes/file_index".into(), int(&|_, _| 0)),
        ];
        for name in self.stats.keys() {
            if self.info.features[name].dtype == Dtype::Image {
                continue;
            }
            for (stat, pick) in [("min", 0), ("max", 1), ("mean", 2), ("std", 3)] {
                let rows = self.episodes.iter().map(|e| {
                    let s = e.stats[name].finish();
                    Some(
                        [s.min, s.max, s.mean, s.std][pick]
                            .iter()
                            .map(|v| Some(*v))
                            .collect::<Vec<_>>(),
                    )
                });
                cols.push((
                    format!("stats/{name}/{stat}"),
                    Arc::new(ListArray::from_iter_primitive::<Float64Type, _, _>(rows)),
                ));
            }
            let counts = self
                .episodes
                .iter()
                .map(|e| Some(vec![Some(e.stats[name].finish().count as f64)]));
            cols.push((
                format!("stats/{name}/count"),
                Arc::new(ListArray::from_iter_primitive::<Float64Type, _, _>(counts)),
            ));
        }
        let schema = Schema::new(
            cols.iter()
                .map(|(k, a)| Field::new(k, a.data_type().clone(), true))
                .collect::<Vec<_>>(),
        );
        let batch =
            RecordBatch::try_new(Arc::new(schema), cols.into_iter().map(|(_, a)| a).collect())
                .map_err(|e| DataError::Usage(e.to_string()))?;
        tables::write(
            &root.join("meta/episodes/chunk-000/file-000.parquet"),
            &batch,
            &[],
        )
    }

    fn write_tasks(&self, root: &Path) -> Result<(), DataError> {
        let schema = Schema::new(vec![
            Field::new("task_index", DataType::Int64, false),
            Field::new("task", DataType::Utf8, false),
        ]);
        let batch = RecordBatch::try_new(
            Arc::new(schema),
            vec![
                Arc::new(Int64Array::from(
                    (0..self.tasks.len() as i64).collect::<Vec<_>>(),
                )),
                Arc::new(StringArray::from(self.tasks.clone())),
            ],
        )
        .map_err(|e| DataError::Usage(e.to_string()))?;
        // pandas metadata makes `pd.read_parquet` restore `task` as the index, as LeRobot expects.
        let pandas = serde_json::json!({
            "index_columns": ["task"], "column_indexes": [],
            "columns": [
                {"name": "task_index", "field_name": "task_index", "pandas_type": "int64", "numpy_type": "int64", "metadata": null},
                {"name": "task", "field_name": "task", "pandas_type": "unicode", "numpy_type": "object", "metadata": null}
            ],
            "creator": {"library": "closedloop", "version": env!("CARGO_PKG_VERSION")}, "pandas_version": "2.2.0"
        });
        tables::write(
            &root.join("meta/tasks.parquet"),
            &batch,
            &[("pandas", pandas.to_string())],
        )
    }
}

/// Hugging Face `datasets` feature metadata, so `datasets` decodes images as `Image`.
fn hf_metadata(info: &DatasetInfo) -> String {
    let feats: serde_json::Map<String, serde_json::Value> = info
        .features
        .iter()
        .map(|(k, f)| {
            let dtype = match f.dtype {
                Dtype::Float32 => "float32",
                Dtype::Float64 => "float64",
                Dtype::Int64 => "int64",
                Dtype::Bool => "bool",
                _ => "string",
            };
            let v = if f.dtype == Dtype::Image {
                serde_json::json!({"_type": "Image"})
            } else if f.shape == [1] {
                serde_json::json!({"dtype": dtype, "_type": "Value"})
            } else {
                serde_json::json!({"feature": {"dtype": dtype, "_type": "Value"}, "length": f.width(), "_type": "List"})
            };
            (k.clone(), v)
        })
        .collect();
    serde_json::json!({"info": {"features": feats}}).to_string()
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
