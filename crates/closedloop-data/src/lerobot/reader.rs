//! Opening a LeRobot v3.0 dataset: metadata, episode table, tasks and every data file,
//! checked against `info.json` (see [`super::validate`] for the content checks).

use super::columns::{Column, from_arrow};
use super::info::DatasetInfo;
use super::video_rows::{self, VideoSpan};
use super::{paths, tables, validate};
use crate::DataError;
use arrow::array::{Array, AsArray, RecordBatch};
use arrow::datatypes::{DataType, Int64Type};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// One row of `meta/episodes/...parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeMeta {
    /// Episode index.
    pub index: usize,
    /// Number of frames.
    pub length: usize,
    /// Global index of the first frame.
    pub from: usize,
    /// One past the global index of the last frame.
    pub to: usize,
    /// Task strings.
    pub tasks: Vec<String>,
    /// Data file (chunk, file) holding the episode.
    pub data_file: (usize, usize),
    /// Other per-episode float-list columns of the episode table (e.g. `initial_qpos`),
    /// by name; LeRobot's own `stats/...` columns are left out.
    pub float_lists: BTreeMap<String, Vec<f64>>,
    /// Where each video feature's frames of the episode are, by feature name.
    pub videos: BTreeMap<String, VideoSpan>,
}

/// An opened dataset with all frames in memory.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// Root folder.
    pub root: PathBuf,
    /// `meta/info.json`.
    pub info: DatasetInfo,
    /// Episode table, by episode index.
    pub episodes: Vec<EpisodeMeta>,
    /// Tasks by task index.
    pub tasks: Vec<String>,
    /// Every feature's values over all frames, in global index order.
    pub columns: BTreeMap<String, Column>,
}

pub(super) fn int_col(batch: &RecordBatch, path: &Path, name: &str) -> Result<Vec<i64>, DataError> {
    let col = batch
        .column_by_name(name)
        .ok_or_else(|| DataError::Schema {
            path: path.into(),
            column: name.into(),
            message: "column missing".into(),
        })?;
    match col.data_type() {
        DataType::Int64 => Ok(col.as_primitive::<Int64Type>().values().to_vec()),
        DataType::Int32 => Ok(col
            .as_primitive::<arrow::datatypes::Int32Type>()
            .values()
            .iter()
            .map(|v| *v as i64)
            .collect()),
        other => Err(DataError::Schema {
            path: path.into(),
            column: name.into(),
            message: format!("expected int64, found {other}"),
        }),
    }
}

fn string_col(batch: &RecordBatch, path: &Path, names: &[&str]) -> Result<Vec<String>, DataError> {
    let col = names
        .iter()
        .find_map(|n| batch.column_by_name(n))
        .ok_or_else(|| DataError::Schema {
            path: path.into(),
            column: names.join(" or "),
            message: "column missing".into(),
        })?;
    match col.data_type() {
        DataType::Utf8 => Ok(col
            .as_string::<i32>()
            .iter()
            .map(|s| s.unwrap_or_default().to_string())
            .collect()),
        DataType::LargeUtf8 => Ok(col
            .as_string::<i64>()
            .iter()
            .map(|s| s.unwrap_or_default().to_string())
            .collect()),
        other => Err(DataError::Schema {
            path: path.into(),
            column: names[0].into(),
            message: format!("expected string, found {other}"),
        }),
    }
}

fn to_usize(v: i64, path: &Path, what: &str) -> Result<usize, DataError> {
    usize::try_from(v).map_err(|_| DataError::Invalid {
        path: path.into(),
        message: format!("{what} is negative ({v})"),
    })
}

impl Dataset {
    /// Opens and checks the dataset at `root`.
    pub fn open(root: &Path) -> Result<Self, DataError> {
        let info = DatasetInfo::load(root)?;
        if !info.codebase_version.starts_with("v3.") {
            return Err(DataError::Invalid {
                path: root.join("meta/info.json"),
                message: format!(
                    "codebase_version {} is not LeRobot v3",
                    info.codebase_version
                ),
            });
        }
        info.check(&root.join("meta/info.json"))?;
        let tasks = Self::read_tasks(root)?;
        let episodes = Self::read_episodes(root, &info)?;
        let mut files: Vec<(usize, usize)> = episodes.iter().map(|e| e.data_file).collect();
        files.sort_unstable();
        files.dedup();
        let mut columns: BTreeMap<String, Column> = BTreeMap::new();
        for (chunk, file) in files {
            let path = paths::inside(root, &info.data_file(chunk, file))?;
            let batch = tables::read(&path)?;
            for (name, feature) in &info.features {
                if feature.dtype == super::Dtype::Video {
                    continue;
                }
                let array = batch
                    .column_by_name(name)
                    .ok_or_else(|| DataError::Schema {
                        path: path.clone(),
                        column: name.clone(),
                        message: "declared in info.json but missing from the data file".into(),
                    })?;
                let col = from_arrow(&path, name, feature, array.as_ref())?;
                match columns.get_mut(name) {
                    Some(c) => c.extend(col)?,
                    None => {
                        columns.insert(name.clone(), col);
                    }
                }
            }
        }
        if let Some(Column::Float { values, .. }) = columns.get("timestamp") {
            let videos = video_rows::read_columns(root, &info, &episodes, values)?;
            columns.extend(videos);
        }
        let ds = Self {
            root: root.to_path_buf(),
            info,
            episodes,
            tasks,
            columns,
        };
        validate::check_content(&ds)?;
        Ok(ds)
    }

    fn read_tasks(root: &Path) -> Result<Vec<String>, DataError> {
        let path = paths::inside(root, "meta/tasks.parquet")?;
        let batch = tables::read(&path)?;
        let names = string_col(&batch, &path, &["task", "__index_level_0__"])?;
        let idx = int_col(&batch, &path, "task_index")?;
        let mut tasks = vec![String::new(); names.len()];
        for (n, i) in names.into_iter().zip(idx) {
            let i = to_usize(i, &path, "task_index")?;
            *tasks.get_mut(i).ok_or_else(|| DataError::Invalid {
                path: path.clone(),
                message: format!("task_index {i} out of range"),
            })? = n;
        }
        Ok(tasks)
    }

    fn read_episodes(root: &Path, info: &DatasetInfo) -> Result<Vec<EpisodeMeta>, DataError> {
        let dir = paths::inside(root, "meta/episodes")?;
        if !dir.is_dir() {
            return Err(DataError::Missing {
                what: "meta/episodes folder",
                path: dir,
            });
        }
        let mut files: Vec<PathBuf> = Vec::new();
        for chunk in std::fs::read_dir(&dir)
            .map_err(|e| DataError::io(&dir, e))?
            .flatten()
        {
            if let Ok(rd) = std::fs::read_dir(chunk.path()) {
                files.extend(
                    rd.flatten()
                        .map(|f| f.path())
                        .filter(|p| p.extension().is_some_and(|e| e == "parquet")),
                );
            }
        }
        files.sort();
        if files.is_empty() {
            return Err(DataError::Missing {
                what: "episode metadata parquet",
                path: dir.join("chunk-000/file-000.parquet"),
            });
        }
        let mut out = Vec::new();
        for path in files {
            paths::confined(root, &path)?;
            let b = tables::read(&path)?;
            let (ep, len, from, to) = (
                int_col(&b, &path, "episode_index")?,
                int_col(&b, &path, "length")?,
                int_col(&b, &path, "dataset_from_index")?,
                int_col(&b, &path, "dataset_to_index")?,
            );
            let (chunk, file) = (
                int_col(&b, &path, "data/chunk_index")?,
                int_col(&b, &path, "data/file_index")?,
            );
            let tasks = b
                .column_by_name("tasks")
                .map(|c| list_of_strings(c.as_ref()))
                .unwrap_or_default();
            let extra: Vec<(String, Vec<Vec<f64>>)> = b
                .schema()
                .fields()
                .iter()
                .filter(|f| !f.name().starts_with("stats/"))
                .filter_map(|f| {
                    let col = b.column_by_name(f.name())?;
                    Some((f.name().clone(), list_of_floats(col.as_ref())?))
                })
                .collect();
            let spans = video_rows::read_spans(&b, &path, info)?;
            for i in 0..b.num_rows() {
                out.push(EpisodeMeta {
                    index: to_usize(ep[i], &path, "episode_index")?,
                    length: to_usize(len[i], &path, "length")?,
                    from: to_usize(from[i], &path, "dataset_from_index")?,
                    to: to_usize(to[i], &path, "dataset_to_index")?,
                    tasks: tasks.get(i).cloned().unwrap_or_default(),
                    data_file: (
                        to_usize(chunk[i], &path, "data/chunk_index")?,
                        to_usize(file[i], &path, "data/file_index")?,
                    ),
                    float_lists: extra
                        .iter()
                        .map(|(n, rows)| (n.clone(), rows[i].clone()))
                        .collect(),
                    videos: spans
                        .iter()
                        .map(|(n, v)| (n.clone(), v[i].clone()))
                        .collect(),
                });
            }
        }
        out.sort_by_key(|e| e.index);
        Ok(out)
    }

    /// The global frame rows of episode `ep`.
    pub fn episode_rows(&self, ep: usize) -> Option<Range<usize>> {
        self.episodes.get(ep).map(|e| e.from..e.to)
    }

    /// A feature's column.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.get(name)
    }

    /// Number of frames.
    pub fn num_frames(&self) -> usize {
        self.columns.get("index").map_or(0, Column::len)
    }
}

fn list_of_strings(col: &dyn Array) -> Vec<Vec<String>> {
    let Some(l) = col.as_list_opt::<i32>() else {
        return vec![];
    };
    (0..l.len())
        .map(|i| {
            let v = l.value(i);
            v.as_string_opt::<i32>()
                .map(|s| {
                    s.iter()
                        .map(|x| x.unwrap_or_default().to_string())
                        .collect()
                })
                .unwrap_or_default()
        })
        .collect()
}

/// A list<float64> or list<float32> column as rows of f64 (None for other types; nulls
/// become NaN).
fn list_of_floats(col: &dyn Array) -> Option<Vec<Vec<f64>>> {
    let l = col.as_list_opt::<i32>()?;
    let rows = (0..l.len()).map(|i| {
        let v = l.value(i);
        if let Some(p) = v.as_primitive_opt::<arrow::datatypes::Float64Type>() {
            Some(p.iter().map(|x| x.unwrap_or(f64::NAN)).collect())
        } else {
            v.as_primitive_opt::<arrow::datatypes::Float32Type>()
                .map(|p| p.iter().map(|x| x.map_or(f64::NAN, f64::from)).collect())
        }
    });
    rows.collect()
}
