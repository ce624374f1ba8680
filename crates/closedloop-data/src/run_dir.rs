//! Run folders: `checkpoints/<run>/` for checkpoints and reports. This is the only place
//! where run paths are built; algorithms receive a [`RunDir`] and ask it for paths.

use crate::{DataError, atomic};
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

    /// Errors when the folder already exists, unless `overwrite` and it is a run folder
    /// closedloop wrote: the check a command makes before any work, so that a refused run
    /// costs nothing.
    pub fn check_replaceable(&self, overwrite: bool) -> Result<(), DataError> {
        if self.root.exists() && !overwrite {
            return Err(DataError::Usage(format!(
                "run folder {} exists: pass --overwrite to replace it",
                self.root.display()
            )));
        }
        atomic::check_replaceable(&self.root)
    }

    /// Replaces the folder with an empty, marked one (an old run in it is removed, and only
    /// if closedloop wrote it); called once the request is known to be valid.
    pub fn recreate(&self) -> Result<(), DataError> {
        let io = |source| DataError::Io {
            path: self.root.clone(),
            source,
        };
        atomic::check_replaceable(&self.root)?;
        if self.root.exists() {
            std::fs::remove_dir_all(&self.root).map_err(io)?;
        }
        std::fs::create_dir_all(&self.root).map_err(io)?;
        atomic::mark(&self.root)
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
