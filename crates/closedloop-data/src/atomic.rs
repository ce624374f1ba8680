//! Atomic writes: content goes to a temporary sibling and is renamed over the target, so
//! readers see either the old output or the complete new one, never a partial file.
//!
//! Every folder built here carries a [`MARKER_FILE`]; `--overwrite` replaces only a folder
//! that has one (or is empty), so a mistyped path never deletes a user's own files. The
//! temporary siblings a killed process left (`.NAME.tmp-PID-…` of a PID no longer running)
//! are removed the next time the same target is written.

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

/// The file that marks a folder as written by closedloop (a dataset, run, checkpoint or
/// report folder), and so as one `--overwrite` may replace.
pub const MARKER_FILE: &str = ".closedloop";

/// Whether `--overwrite` may replace `target`: it is missing, an empty folder, or a folder
/// with closedloop's [`MARKER_FILE`]. Anything else (a user's folder, a file, a dataset
/// another tool wrote) is refused with the reason.
pub fn check_replaceable(target: &Path) -> Result<(), DataError> {
    if !target.exists() && target.symlink_metadata().is_err() {
        return Ok(());
    }
    let refuse = |why: &str| {
        DataError::Usage(format!(
            "{}: {why}; --overwrite only replaces a folder closedloop wrote (one holding \
             {MARKER_FILE}): move it away or choose another path",
            target.display()
        ))
    };
    let meta = target
        .symlink_metadata()
        .map_err(|e| DataError::io(target, e))?;
    if !meta.is_dir() {
        return Err(refuse("is not a folder"));
    }
    if target.join(MARKER_FILE).is_file() {
        return Ok(());
    }
    let empty = std::fs::read_dir(target)
        .map_err(|e| DataError::io(target, e))?
        .next()
        .is_none();
    if empty {
        Ok(())
    } else {
        Err(refuse("is not a folder closedloop wrote"))
    }
}

/// Writes [`MARKER_FILE`] into `dir`.
pub fn mark(dir: &Path) -> Result<(), DataError> {
    let text = format!(
        "{{\"written_by\": \"closedloop\", \"version\": \"{}\"}}\n",
        env!("CARGO_PKG_VERSION")
    );
    let path = dir.join(MARKER_FILE);
    std::fs::write(&path, text).map_err(|e| DataError::io(&path, e))
}

/// Removes the temporary siblings of `target` that a process no longer running left
/// behind (Linux: the PID in the name has no `/proc` entry); best effort, errors ignored.
fn sweep_stale(target: &Path) {
    if !cfg!(target_os = "linux") {
        return;
    }
    let (Some(parent), Some(name)) = (target.parent(), target.file_name()) else {
        return;
    };
    let parent = if parent.as_os_str().is_empty() {
        Path::new(".")
    } else {
        parent
    };
    let prefix = format!(".{}.tmp-", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file
            .strip_prefix(&prefix)
            .and_then(|rest| rest.split('-').next())
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid == std::process::id() || Path::new("/proc").join(pid.to_string()).exists() {
            continue;
        }
        let p = entry.path();
        let _ = if p.is_dir() {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
    }
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, fsync, rename).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), DataError> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| DataError::io(parent, e))?;
    }
    sweep_stale(path);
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
    /// Starts building `target`. Fails if `target` exists and `overwrite` is false, or if
    /// it exists and is not replaceable (see [`check_replaceable`]).
    pub fn create(target: &Path, overwrite: bool) -> Result<Self, DataError> {
        if target.exists() && !overwrite {
            return Err(DataError::Usage(format!(
                "{} already exists (pass --overwrite to replace it)",
                target.display()
            )));
        }
        check_replaceable(target)?;
        if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| DataError::io(parent, e))?;
        }
        sweep_stale(target);
        let tmp = temp_sibling(target);
        std::fs::create_dir_all(&tmp).map_err(|e| DataError::io(&tmp, e))?;
        mark(&tmp)?;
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
        AtomicDir::create(&target, true)
            .expect("a folder we wrote is replaceable")
            .commit()
            .expect("commit");
    }

    #[test]
    fn overwrite_refuses_folders_we_did_not_write_and_sweeps_dead_temps() {
        let root = tempfile::tempdir().expect("tempdir");
        let mine = root.path().join("notes");
        std::fs::create_dir_all(&mine).expect("mkdir");
        std::fs::write(mine.join("thesis.tex"), b"years of work").expect("write");
        let e = AtomicDir::create(&mine, true)
            .expect_err("not ours")
            .to_string();
        assert!(e.contains("not a folder closedloop wrote"), "{e}");
        assert_eq!(
            std::fs::read(mine.join("thesis.tex")).expect("kept"),
            b"years of work"
        );
        let file = root.path().join("file");
        std::fs::write(&file, b"x").expect("write");
        assert!(
            AtomicDir::create(&file, true).is_err(),
            "a file is not replaced"
        );
        let empty = root.path().join("empty");
        std::fs::create_dir_all(&empty).expect("mkdir");
        AtomicDir::create(&empty, true).expect("an empty folder is replaceable");
        // Temporaries of a dead process (PID 0 never names a user process) go; others stay.
        let target = root.path().join("ds");
        let dead = root.path().join(".ds.tmp-0-123");
        let alive = root
            .path()
            .join(format!(".ds.tmp-{}-1", std::process::id()));
        std::fs::create_dir_all(&dead).expect("mkdir");
        std::fs::create_dir_all(&alive).expect("mkdir");
        let d = AtomicDir::create(&target, false).expect("create");
        assert!(
            !dead.exists() || !cfg!(target_os = "linux"),
            "dead temp swept"
        );
        assert!(alive.exists(), "a live process' temp is kept");
        d.commit().expect("commit");
        assert!(target.join(MARKER_FILE).is_file());
    }
}
