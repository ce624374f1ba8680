//! `closedloop-data`: the only closedloop crate that knows paths and on-disk formats.
//!
//! - [`lerobot`]: LeRobot v3.0 datasets — `meta/info.json`, `meta/stats.json`,
//!   `meta/tasks.parquet`, `meta/episodes/chunk-000/file-000.parquet`,
//!   `data/chunk-000/file-000.parquet` — written and read with the same schema the Python
//!   `lerobot`/`datasets`/`pyarrow` tools use, and validated (missing files, wrong schema,
//!   truncated parquet, NaN values, inconsistent indices).
//! - [`checkpoint`]: safetensors weights with stable tensor names + `config.json` +
//!   `metrics.json`, with name/shape checks on load.
//! - [`npy`]: NumPy `.npy` float64 arrays (benchmark inputs for the NumPy references).
//! - [`run_dir`]: run folders under `checkpoints/`, the one place run paths are built.
//! - [`atomic`]: every write goes to a temporary file or folder beside its target and is
//!   renamed into place, so a failure never leaves a half-written output.
//!
//! It knows no algorithm and no simulator.

pub mod atomic;
pub mod checkpoint;
pub mod error;
pub mod lerobot;
pub mod npy;
pub mod run_dir;

pub use checkpoint::{Checkpoint, TensorSpec};
pub use error::DataError;
pub use lerobot::{Column, Dataset, DatasetWriter, Dtype, Feature, FeatureValue, ValidationReport};
pub use run_dir::RunDir;
