//! Run folders: `checkpoints/<run>/` for checkpoints and reports. This is the only place
//! where run paths are built; algorithms receive a [`RunDir`] and ask it for paths.

use crate::DataError;
use std::path::{Path, PathBuf};

/// A run's folder under a checkpoints root.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunDir {
    root: PathBuf,
}

impl RunDir {
    /// The run `name` under `checkpoints_root`; names are a single path component of
    /// `[A-Za-z0-9._-]`.
    pub fn new(checkpoints_root: &Path, name: &str) -> Result<Self, DataError> {
        let ok = !name.is_empty()
            && name != "."
            && name != ".."
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "._-".contains(c));
        if !ok {
            return Err(DataError::Usage(format!(
                "invalid run name '{name}': use letters, digits, '.', '_' and '-'"
            )));
        }
        Ok(Self {
            root: checkpoints_root.join(name),
        })
    }

    /// The run folder.
    pub fn path(&self) -> &Path {
        &self.root
    }

    /// The checkpoint folder of a named stage (`final`, `iter-0010`, ...).
    pub fn checkpoint(&self, stage: &str) -> PathBuf {
        self.root.join(stage)
    }

    /// The report folder.
    pub fn report(&self) -> PathBuf {
        self.root.join("report")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_path_escapes() {
        assert!(RunDir::new(Path::new("checkpoints"), "../x").is_err());
        assert!(RunDir::new(Path::new("checkpoints"), "a/b").is_err());
        let r = RunDir::new(Path::new("checkpoints"), "ppo-reacher_1").expect("valid");
        assert_eq!(
            r.checkpoint("final"),
            Path::new("checkpoints/ppo-reacher_1/final")
        );
    }
}
