//! Atomic writes: content goes to a temporary sibling and is renamed over the target, so
//! readers see either the old output or the complete new one, never a partial file.

use crate::DataError;
use std::io::Write;
use std::path::{Path, PathBuf};

fn temp_sibling(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let unique = format!(
        ".{name}.tmp-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    );
    target.with_file_name(unique)
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, fsync, rename).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), DataError> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| DataError::io(parent, e))?;
    }
    let tmp = temp_sibling(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(DataError::io(path, e));
    }
    Ok(())
}

/// A folder being built: it is populated under a temporary name and renamed to its final
/// name by [`AtomicDir::commit`]; dropped uncommitted, it is deleted.
#[derive(Debug)]
pub struct AtomicDir {
    target: PathBuf,
    tmp: PathBuf,
    committed: bool,
}

impl AtomicDir {
    /// Starts building `target`. Fails if `target` exists and `overwrite` is false.
    pub fn create(target: &Path, overwrite: bool) -> Result<Self, DataError> {
        if target.exists() && !overwrite {
            return Err(DataError::Usage(format!(
                "{} already exists (pass --overwrite to replace it)",
                target.display()
            )));
        }
        if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| DataError::io(parent, e))?;
        }
        let tmp = temp_sibling(target);
        std::fs::create_dir_all(&tmp).map_err(|e| DataError::io(&tmp, e))?;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            committed: false,
        })
    }

    /// Where to write the folder's content now.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// The final location.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Moves the finished folder into place (replacing an existing one).
    pub fn commit(mut self) -> Result<PathBuf, DataError> {
        if self.target.exists() {
            let old = temp_sibling(&self.target);
            std::fs::rename(&self.target, &old).map_err(|e| DataError::io(&self.target, e))?;
            std::fs::rename(&self.tmp, &self.target).map_err(|e| DataError::io(&self.target, e))?;
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&self.tmp, &self.target).map_err(|e| DataError::io(&self.target, e))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for AtomicDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_dir_leaves_nothing() {
        let root = tempfile::tempdir().expect("tempdir");
        let target = root.path().join("ds");
        {
            let d = AtomicDir::create(&target, false).expect("create");
            write_file(&d.path().join("a.txt"), b"x").expect("write");
        }
        assert!(!target.exists());
        assert_eq!(
            std::fs::read_dir(root.path()).expect("ls").count(),
            0,
            "temporary folder removed"
        );
        let d = AtomicDir::create(&target, false).expect("create");
        write_file(&d.path().join("a.txt"), b"y").expect("write");
        d.commit().expect("commit");
        assert_eq!(std::fs::read(target.join("a.txt")).expect("read"), b"y");
        assert!(
            AtomicDir::create(&target, false).is_err(),
            "refuses to clobber"
        );
    }
}
