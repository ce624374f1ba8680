//! The rows of a dataset's video features: where each episode's frames are (the episode
//! table's `videos/<key>/...` columns) and the decoded frame of every data row, matched by
//! time (see [`super::video`]). Each video file is decoded once, files in parallel.

use super::columns::Column;
use super::info::{DatasetInfo, Dtype};
use super::paths;
use super::reader::{EpisodeMeta, int_col};
use super::video::{self, DecodedVideo};
use crate::DataError;
use arrow::array::{AsArray, RecordBatch};
use arrow::datatypes::{DataType, Float32Type, Float64Type};
use std::collections::BTreeMap;
use std::path::Path;

/// Where one episode's frames of one video feature are.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoSpan {
    /// Chunk of the video file.
    pub chunk: usize,
    /// File within the chunk.
    pub file: usize,
    /// Time (s) of the episode's first frame in the file.
    pub from_timestamp: f64,
    /// Time (s) just past the episode's last frame in the file.
    pub to_timestamp: f64,
}

fn float_col(batch: &RecordBatch, path: &Path, name: &str) -> Result<Vec<f64>, DataError> {
    let col = batch
        .column_by_name(name)
        .ok_or_else(|| DataError::Schema {
            path: path.into(),
            column: name.into(),
            message: "column missing (every video feature needs its episode times)".into(),
        })?;
    match col.data_type() {
        DataType::Float64 => Ok(col.as_primitive::<Float64Type>().values().to_vec()),
        DataType::Float32 => Ok(col
            .as_primitive::<Float32Type>()
            .values()
            .iter()
            .map(|v| f64::from(*v))
            .collect()),
        other => Err(DataError::Schema {
            path: path.into(),
            column: name.into(),
            message: format!("expected float64, found {other}"),
        }),
    }
}

/// Each video feature's spans for the rows of one episode-table file.
pub(super) fn read_spans(
    batch: &RecordBatch,
    path: &Path,
    info: &DatasetInfo,
) -> Result<BTreeMap<String, Vec<VideoSpan>>, DataError> {
    let mut out = BTreeMap::new();
    for (key, _) in info
        .features
        .iter()
        .filter(|(_, f)| f.dtype == Dtype::Video)
    {
        let col = |what: &str| format!("videos/{key}/{what}");
        let (chunk, file) = (
            int_col(batch, path, &col("chunk_index"))?,
            int_col(batch, path, &col("file_index"))?,
        );
        let (from, to) = (
            float_col(batch, path, &col("from_timestamp"))?,
            float_col(batch, path, &col("to_timestamp"))?,
        );
        let spans = (0..batch.num_rows())
            .map(|i| {
                let index = |v: i64, what: &str| {
                    usize::try_from(v).map_err(|_| DataError::Invalid {
                        path: path.into(),
                        message: format!("{} is negative ({v})", col(what)),
                    })
                };
                Ok(VideoSpan {
                    chunk: index(chunk[i], "chunk_index")?,
                    file: index(file[i], "file_index")?,
                    from_timestamp: from[i],
                    to_timestamp: to[i],
                })
            })
            .collect::<Result<Vec<_>, DataError>>()?;
        out.insert(key.clone(), spans);
    }
    Ok(out)
}

/// Every video feature's frames, one per data row in global order; `timestamps` is the
/// data's `timestamp` column (time within the episode).
pub(super) fn read_columns(
    root: &Path,
    info: &DatasetInfo,
    episodes: &[EpisodeMeta],
    timestamps: &[f64],
) -> Result<BTreeMap<String, Column>, DataError> {
    use rayon::prelude::*;
    let mut out = BTreeMap::new();
    for (key, feature) in info
        .features
        .iter()
        .filter(|(_, f)| f.dtype == Dtype::Video)
    {
        let info_path = root.join("meta/info.json");
        let mut files: Vec<(usize, usize)> = Vec::new();
        for e in episodes {
            let span = e.videos.get(key).ok_or_else(|| DataError::Invalid {
                path: info_path.clone(),
                message: format!("episode {} has no video span for '{key}'", e.index),
            })?;
            files.push((span.chunk, span.file));
        }
        files.sort_unstable();
        files.dedup();
        let decoded: Vec<((usize, usize), DecodedVideo)> = files
            .par_iter()
            .map(|&(c, f)| {
                let rel = info
                    .video_file(key, c, f)
                    .ok_or_else(|| DataError::Invalid {
                        path: info_path.clone(),
                        message: format!(
                            "feature '{key}' is a video but info.json has no video_path"
                        ),
                    })?;
                let path = paths::inside(root, &rel)?;
                if !path.is_file() {
                    return Err(DataError::Missing {
                        what: "video file",
                        path,
                    });
                }
                Ok(((c, f), video::decode(&path)?))
            })
            .collect::<Result<_, DataError>>()?;
        let decoded: BTreeMap<(usize, usize), DecodedVideo> = decoded.into_iter().collect();
        let (height, width) = (feature.shape[0], feature.shape[1]);
        for ((c, f), v) in &decoded {
            if (v.height, v.width) != (height, width) {
                return Err(DataError::Invalid {
                    path: root.join(info.video_file(key, *c, *f).unwrap_or_default()),
                    message: format!(
                        "video frames are {}x{} (height x width), info.json declares {:?} for '{key}'",
                        v.height, v.width, feature.shape
                    ),
                });
            }
        }
        let mut frames = vec![Vec::new(); timestamps.len()];
        for e in episodes {
            let span = &e.videos[key];
            let v = &decoded[&(span.chunk, span.file)];
            for row in e.from..e.to.min(timestamps.len()) {
                let t = span.from_timestamp + timestamps[row];
                let k = v.frame_at(t).ok_or_else(|| DataError::Invalid {
                    path: root.join(
                        info.video_file(key, span.chunk, span.file)
                            .unwrap_or_default(),
                    ),
                    message: format!(
                        "feature '{key}' episode {} frame {}: no video frame at {t:.4} s \
                         (the file's {} frames span {:.4}..{:.4} s)",
                        e.index,
                        row - e.from,
                        v.times.len(),
                        v.times.first().copied().unwrap_or(0.0),
                        v.times.last().copied().unwrap_or(0.0)
                    ),
                })?;
                frames[row] = v.frames[k].clone();
            }
        }
        out.insert(
            key.clone(),
            Column::Video {
                height,
                width,
                frames,
            },
        );
    }
    Ok(out)
}
