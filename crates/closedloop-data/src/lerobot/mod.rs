//! LeRobot v3.0 datasets.
//!
//! Layout (paths relative to the dataset root):
//!
//! ```text
//! meta/info.json                              features, fps, counts, path templates
//! meta/stats.json                             per-feature min/max/mean/std/count
//! meta/tasks.parquet                          task (string, pandas index) → task_index
//! meta/episodes/chunk-000/file-000.parquet    one row per episode: length, index ranges, files
//! data/chunk-000/file-000.parquet             one row per frame
//! ```
//!
//! Frame columns follow LeRobot's (and Hugging Face `datasets`') arrow types: a feature of
//! shape `[1]` is a scalar column, shape `[n]` a `fixed_size_list<n>`, and an image
//! (`dtype: image`) a `struct<bytes: binary, path: string>` holding PNG bytes. The standard
//! columns `timestamp`, `frame_index`, `episode_index`, `index`, `task_index` are filled by
//! the writer. Cameras stored as videos (`dtype: video`, LeRobot's default) are read from
//! `videos/<key>/chunk-XXX/file-YYY.mp4` through FFmpeg ([`video`]); the writer stores
//! images inline, and [`video::encode`] writes LeRobot-style AV1 files.

mod columns;
mod info;
mod meta;
mod paths;
mod reader;
mod stats;
mod tables;
mod validate;
pub mod video;
mod video_rows;
mod writer;

pub use columns::Column;
pub use info::{DatasetInfo, Dtype, Feature, STANDARD_FEATURES};
pub use paths::MAX_METADATA_BYTES;
pub use reader::{Dataset, EpisodeMeta};
pub use stats::FeatureStats;
pub use validate::ValidationReport;
pub use video_rows::VideoSpan;
pub use writer::{DatasetWriter, FeatureValue};

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_safety;
#[cfg(test)]
mod tests_video;
