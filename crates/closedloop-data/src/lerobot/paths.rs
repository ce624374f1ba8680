//! Paths that a dataset's own metadata names (the `data_path` template, the episode and task
//! tables, `stats.json`), resolved inside the dataset root: no absolute path, no `..`, and
//! no symlink whose target leaves the root. Metadata files are read with a size cap, so a
//! corrupt or hostile `info.json` cannot exhaust memory.
//!
//! This confines what a dataset *names*; it does not sandbox the process (a caller may still
//! pass any root it likes).

use crate::DataError;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// The largest JSON metadata file read (`info.json`, `stats.json`): 64 MiB, far above the
/// few kB LeRobot writes even for hundreds of features.
pub const MAX_METADATA_BYTES: u64 = 64 << 20;

/// `relative` (a path from the dataset's metadata) joined to `root`, refused when it is
/// absolute, climbs with `..`, or exists but resolves (through symlinks) outside `root`.
pub fn inside(root: &Path, relative: &str) -> Result<PathBuf, DataError> {
    let bad = |why: &str| DataError::Invalid {
        path: root.to_path_buf(),
        message: format!(
            "the path '{relative}' named by the dataset's metadata {why}: every file a \
             dataset names must lie inside its folder"
        ),
    };
    if relative.is_empty() {
        return Err(bad("is empty"));
    }
    for c in Path::new(relative).components() {
        match c {
            Component::Normal(_) | Component::CurDir => {}
            Component::ParentDir => return Err(bad("climbs out with '..'")),
            Component::RootDir | Component::Prefix(_) => return Err(bad("is absolute")),
        }
    }
    let path = root.join(relative);
    confined(root, &path)?;
    Ok(path)
}

/// Errors when `path` exists and its real location (symlinks followed) is outside the real
/// location of `root`. A missing `path` passes: opening it reports that.
pub fn confined(root: &Path, path: &Path) -> Result<(), DataError> {
    let Ok(real) = std::fs::canonicalize(path) else {
        return Ok(());
    };
    let real_root = std::fs::canonicalize(root).map_err(|e| DataError::io(root, e))?;
    if real.starts_with(&real_root) {
        return Ok(());
    }
    Err(DataError::Invalid {
        path: path.to_path_buf(),
        message: format!(
            "resolves to {} outside the dataset folder {} (a symlink leaving the dataset is \
             not followed)",
            real.display(),
            real_root.display()
        ),
    })
}

/// Reads a JSON metadata file of the dataset at `root` as text, refusing files outside the
/// root and files over [`MAX_METADATA_BYTES`].
pub fn read_metadata(root: &Path, path: &Path, what: &'static str) -> Result<String, DataError> {
    confined(root, path)?;
    let file = std::fs::File::open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => DataError::Missing {
            what,
            path: path.to_path_buf(),
        },
        _ => DataError::io(path, e),
    })?;
    let too_big = |bytes: u64| DataError::Invalid {
        path: path.to_path_buf(),
        message: format!(
            "{what} is {:.0} MB; metadata files are capped at {} MB",
            bytes as f64 / 1e6,
            MAX_METADATA_BYTES >> 20
        ),
    };
    let len = file.metadata().map_err(|e| DataError::io(path, e))?.len();
    if len > MAX_METADATA_BYTES {
        return Err(too_big(len));
    }
    let mut text = String::new();
    file.take(MAX_METADATA_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| DataError::io(path, e))?;
    if text.len() as u64 > MAX_METADATA_BYTES {
        return Err(too_big(text.len() as u64));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_escapes_and_accepts_inside() {
        let dir = tempfile::tempdir().expect("tempdir");
        let root = dir.path().join("ds");
        std::fs::create_dir_all(root.join("data")).expect("mkdir");
        assert!(inside(&root, "data/chunk-000/file-000.parquet").is_ok());
        for bad in ["../x.parquet", "data/../../x", "/etc/passwd", ""] {
            let e = inside(&root, bad).expect_err(bad).to_string();
            assert!(e.contains("inside its folder"), "{bad}: {e}");
        }
        let outside = dir.path().join("elsewhere.parquet");
        std::fs::write(&outside, b"x").expect("write");
        std::os::unix::fs::symlink(&outside, root.join("data/link.parquet")).expect("symlink");
        let e = inside(&root, "data/link.parquet").expect_err("symlink out");
        assert!(e.to_string().contains("outside the dataset folder"), "{e}");
    }

    #[test]
    fn metadata_over_the_cap_is_refused_without_reading_it() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("info.json");
        let f = std::fs::File::create(&path).expect("create");
        f.set_len(MAX_METADATA_BYTES + 1).expect("sparse file");
        let e = read_metadata(dir.path(), &path, "meta/info.json").expect_err("too big");
        assert!(e.to_string().contains("capped at 64 MB"), "{e}");
    }
}
