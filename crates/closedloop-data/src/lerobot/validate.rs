//! Content checks of an opened dataset: counts agree with `info.json`, episode ranges are
//! contiguous, `episode_index`/`frame_index`/`index`/`task_index` are consistent per row,
//! timestamps follow `fps`, float values are finite, images are decodable PNGs of the
//! declared shape, and `meta/stats.json` covers every numeric feature.

use super::columns::Column;
use super::info::{Dtype, STANDARD_FEATURES};
use super::reader::Dataset;
use crate::DataError;
use serde::Serialize;

/// What `dataset validate` and `dataset info` report.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationReport {
    /// Dataset root.
    pub root: String,
    /// Codebase version.
    pub codebase_version: String,
    /// Robot type.
    pub robot_type: Option<String>,
    /// Frames per second.
    pub fps: u32,
    /// Number of episodes.
    pub episodes: usize,
    /// Number of frames.
    pub frames: usize,
    /// Tasks.
    pub tasks: Vec<String>,
    /// (name, dtype, shape, first names) per feature.
    pub features: Vec<(String, Dtype, Vec<usize>, Vec<String>)>,
    /// Episode lengths.
    pub episode_lengths: Vec<usize>,
}

impl ValidationReport {
    /// Builds the report of a dataset that passed its checks.
    pub fn of(ds: &Dataset) -> Self {
        Self {
            root: ds.root.display().to_string(),
            codebase_version: ds.info.codebase_version.clone(),
            robot_type: ds.info.robot_type.clone(),
            fps: ds.info.fps,
            episodes: ds.episodes.len(),
            frames: ds.num_frames(),
            tasks: ds.tasks.clone(),
            features: ds
                .info
                .features
                .iter()
                .map(|(k, f)| {
                    (
                        k.clone(),
                        f.dtype,
                        f.shape.clone(),
                        f.names.clone().unwrap_or_default(),
                    )
                })
                .collect(),
            episode_lengths: ds.episodes.iter().map(|e| e.length).collect(),
        }
    }
}

/// Runs the content checks; the first violation is returned as an error.
pub fn check_content(ds: &Dataset) -> Result<(), DataError> {
    let bad = |message: String| DataError::Invalid {
        path: ds.root.clone(),
        message,
    };
    for (name, _) in STANDARD_FEATURES {
        if !ds.info.features.contains_key(name) {
            return Err(bad(format!(
                "info.json lacks the standard feature '{name}'"
            )));
        }
    }
    let n = ds.num_frames();
    if n != ds.info.total_frames {
        return Err(bad(format!(
            "data files hold {n} frames, info.json says total_frames = {}",
            ds.info.total_frames
        )));
    }
    if ds.episodes.len() != ds.info.total_episodes {
        return Err(bad(format!(
            "{} episodes in meta/episodes, info.json says total_episodes = {}",
            ds.episodes.len(),
            ds.info.total_episodes
        )));
    }
    if ds.tasks.len() != ds.info.total_tasks {
        return Err(bad(format!(
            "{} tasks in meta/tasks.parquet, info.json says total_tasks = {}",
            ds.tasks.len(),
            ds.info.total_tasks
        )));
    }
    if ds.episodes.is_empty() || n == 0 {
        return Err(bad(format!(
            "the dataset holds no frames ({} episodes, {n} frames): nothing to read",
            ds.episodes.len()
        )));
    }
    let ints = |name: &str| {
        ds.column(name)
            .and_then(Column::ints)
            .ok_or_else(|| bad(format!("'{name}' is not an int64 column")))
    };
    let (ep_col, fi_col, idx_col, task_col) = (
        ints("episode_index")?,
        ints("frame_index")?,
        ints("index")?,
        ints("task_index")?,
    );
    let ts = ds
        .column("timestamp")
        .ok_or_else(|| bad("no timestamp column".into()))?;
    let mut next = 0;
    for (k, e) in ds.episodes.iter().enumerate() {
        if e.index != k {
            return Err(bad(format!(
                "meta/episodes row {k} has episode_index {}: episodes must be numbered 0, 1, \
                 2, ... without gaps",
                e.index
            )));
        }
        if e.from != next || e.to < e.from || e.to - e.from != e.length || e.to > n {
            return Err(bad(format!(
                "episode {k}: index/range [{}, {}) length {} does not continue at frame {next}",
                e.from, e.to, e.length
            )));
        }
        for row in e.from..e.to {
            let fi = (row - e.from) as i64;
            if ep_col[row] != k as i64 || fi_col[row] != fi || idx_col[row] != row as i64 {
                return Err(bad(format!(
                    "frame {row}: episode_index {} frame_index {} index {}, expected {k}, {fi}, {row}",
                    ep_col[row], fi_col[row], idx_col[row]
                )));
            }
            if task_col[row] < 0 || task_col[row] as usize >= ds.tasks.len() {
                return Err(bad(format!(
                    "frame {row}: task_index {} has no task",
                    task_col[row]
                )));
            }
            let t = ts.float_row(row).map_or(f64::NAN, |r| r[0]);
            if (t - fi as f64 / ds.info.fps as f64).abs() > 1e-4 {
                return Err(bad(format!(
                    "episode {k} frame {fi}: timestamp {t} s does not match fps {}",
                    ds.info.fps
                )));
            }
        }
        next = e.to;
    }
    if next != n {
        return Err(bad(format!("episodes cover {next} frames, data has {n}")));
    }
    let row_episode = |row: usize| {
        ds.episodes
            .iter()
            .position(|e| (e.from..e.to).contains(&row))
            .unwrap_or(0)
    };
    for (name, f) in &ds.info.features {
        match (&ds.columns[name], f.dtype) {
            (Column::Float { width, values }, _) => {
                if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                    let row = i / width;
                    let ep = row_episode(row);
                    return Err(bad(format!(
                        "feature '{name}' dimension {} is {} at episode {ep} frame {}",
                        i % width,
                        values[i],
                        row - ds.episodes[ep].from
                    )));
                }
            }
            (Column::Image(pngs), Dtype::Image) => check_images(ds, name, &f.shape, pngs)?,
            _ => {}
        }
    }
    check_stats(ds)
}

fn check_images(
    ds: &Dataset,
    name: &str,
    shape: &[usize],
    pngs: &[Vec<u8>],
) -> Result<(), DataError> {
    use rayon::prelude::*;
    let first_bad = pngs
        .par_iter()
        .enumerate()
        .find_map_first(|(row, png)| check_png(png, shape).err().map(|why| (row, why)));
    let Some((row, why)) = first_bad else {
        return Ok(());
    };
    let ep = ds
        .episodes
        .iter()
        .find(|e| (e.from..e.to).contains(&row))
        .map_or((0, row), |e| (e.index, row - e.from));
    Err(DataError::Invalid {
        path: ds.root.clone(),
        message: format!("feature '{name}' episode {} frame {}: {why}", ep.0, ep.1),
    })
}

/// Decodes one PNG fully (every chunk's CRC, every row), after checking from its header
/// that it has the declared size, so a forged header claiming a huge image is refused
/// without allocating for it.
fn check_png(png: &[u8], shape: &[usize]) -> Result<(), String> {
    const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";
    if !png.starts_with(PNG_MAGIC) {
        return Err("not PNG bytes".into());
    }
    let reader =
        || image::ImageReader::with_format(std::io::Cursor::new(png), image::ImageFormat::Png);
    let (w, h) = reader().into_dimensions().map_err(|e| e.to_string())?;
    if shape.len() == 3 && (h as usize, w as usize) != (shape[0], shape[1]) {
        return Err(format!(
            "image is {h}x{w} (height x width), info.json declares {:?}",
            shape
        ));
    }
    reader().decode().map(|_| ()).map_err(|e| e.to_string())
}

fn check_stats(ds: &Dataset) -> Result<(), DataError> {
    let path = ds.root.join("meta/stats.json");
    let text = super::paths::read_metadata(&ds.root, &path, "meta/stats.json")?;
    let stats: serde_json::Value = serde_json::from_str(&text).map_err(|e| DataError::Json {
        path: path.clone(),
        message: e.to_string(),
    })?;
    for (name, f) in ds.info.user_features() {
        if matches!(f.dtype, Dtype::Float32 | Dtype::Float64)
            && stats.get(name).and_then(|s| s.get("mean")).is_none()
        {
            return Err(DataError::Invalid {
                path,
                message: format!("stats.json has no mean for feature '{name}'"),
            });
        }
    }
    Ok(())
}
