//! The crate's error type.

use thiserror::Error;

/// Why a tactile computation refused its input.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TactileError {
    /// A configuration value out of its range.
    #[error("invalid configuration: {0}")]
    Config(String),
    /// Patches of one length given to a dictionary of another.
    #[error("the dictionary's codewords have {dictionary} values but the patches have {patches}")]
    PatchSize {
        /// Codeword length of the dictionary.
        dictionary: usize,
        /// Length of the offending patches.
        patches: usize,
    },
    /// A tactile sequence with fewer frames than the temporal pyramid has cells on its
    /// finest level.
    #[error(
        "the tactile sequence has {frames} frames but the temporal pyramid's finest level splits it into {cells} cells"
    )]
    SequenceTooShort {
        /// Frames in the sequence.
        frames: usize,
        /// Cells on the finest temporal level.
        cells: usize,
    },
    /// Inputs whose shapes do not agree.
    #[error("shape mismatch: {0}")]
    Shape(String),
    /// The simulator refused or failed (its message).
    #[error("simulator: {0}")]
    Sim(String),
    /// A dataset or file could not be read or written (its message).
    #[error("data: {0}")]
    Data(String),
    /// A cross-validation fold (or a training set) with examples of one class only.
    #[error("degenerate fold: {0}")]
    DegenerateFold(String),
}
