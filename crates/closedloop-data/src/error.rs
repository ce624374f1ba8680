//! Errors of the data layer; each names the file and, where it applies, the feature,
//! episode or tensor at fault.

use std::path::PathBuf;

/// A data-layer error.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A file or folder operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The path involved.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A required file is absent.
    #[error("missing {what}: {path}")]
    Missing {
        /// What the file is.
        what: &'static str,
        /// Where it should be.
        path: PathBuf,
    },
    /// A JSON file could not be parsed or has the wrong fields.
    #[error("{path}: invalid JSON: {message}")]
    Json {
        /// The file.
        path: PathBuf,
        /// serde's message.
        message: String,
    },
    /// A parquet file could not be read (truncated, corrupt, or not parquet).
    #[error("{path}: cannot read parquet ({message}); the file may be truncated or not parquet")]
    Parquet {
        /// The file.
        path: PathBuf,
        /// The parquet/arrow message.
        message: String,
    },
    /// A parquet file's columns do not match the dataset's declared features.
    #[error("{path}: schema mismatch for '{column}': {message}")]
    Schema {
        /// The file.
        path: PathBuf,
        /// The column.
        column: String,
        /// What differs.
        message: String,
    },
    /// Dataset content breaks an invariant (NaN, index gaps, counts).
    #[error("{path}: {message}")]
    Invalid {
        /// The dataset root or file.
        path: PathBuf,
        /// What is wrong, with feature/episode/frame.
        message: String,
    },
    /// Bad arguments from the caller (writer misuse, unknown feature).
    #[error("{0}")]
    Usage(String),
    /// A checkpoint does not match what the loader expects.
    #[error("checkpoint {path}: {message}")]
    Checkpoint {
        /// The checkpoint folder.
        path: PathBuf,
        /// Which tensor and how it differs.
        message: String,
    },
    /// An image could not be encoded or decoded.
    #[error("image: {0}")]
    Image(String),
    /// The video libraries failed or lack a codec.
    #[error("video: {0}")]
    Video(String),
}

impl DataError {
    /// An I/O error at `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        DataError::Io {
            path: path.into(),
            source,
        }
    }
}
