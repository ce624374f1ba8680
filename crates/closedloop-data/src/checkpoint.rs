//! Checkpoints: a folder with `model.safetensors` (f32 tensors under stable, dotted names
//! such as `trunk.conv1.weight`), `config.json` (the model/algorithm config that made it)
//! and `metrics.json`. The folder is written atomically. Loading against an expected list
//! of tensors reports every missing, unexpected and mis-shaped tensor by name.
//! The safetensors file is readable by Python's `safetensors` package (`safe_open`).

use crate::DataError;
use crate::atomic::{AtomicDir, write_file};
use safetensors::tensor::{Dtype as StDtype, SafeTensors, TensorView};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The weights file inside a checkpoint folder.
pub const WEIGHTS_FILE: &str = "model.safetensors";

/// A tensor's name and shape.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct TensorSpec {
    /// Stable dotted name.
    pub name: String,
    /// Shape.
    pub shape: Vec<usize>,
}

/// A loaded checkpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// Folder it was read from.
    pub dir: PathBuf,
    /// f32 tensors by name: (shape, row-major values).
    pub tensors: BTreeMap<String, (Vec<usize>, Vec<f32>)>,
    /// `config.json`.
    pub config: serde_json::Value,
    /// `metrics.json`.
    pub metrics: serde_json::Value,
}

fn cerr(dir: &Path, message: String) -> DataError {
    DataError::Checkpoint {
        path: dir.to_path_buf(),
        message,
    }
}

impl Checkpoint {
    /// Writes a checkpoint folder at `dir` (replacing an existing one).
    pub fn save(
        dir: &Path,
        tensors: &BTreeMap<String, (Vec<usize>, Vec<f32>)>,
        config: &serde_json::Value,
        metrics: &serde_json::Value,
    ) -> Result<PathBuf, DataError> {
        let mut bytes: Vec<(String, Vec<usize>, Vec<u8>)> = Vec::with_capacity(tensors.len());
        for (name, (shape, values)) in tensors {
            if shape.iter().product::<usize>() != values.len() {
                return Err(cerr(
                    dir,
                    format!(
                        "tensor '{name}': shape {shape:?} but {} values",
                        values.len()
                    ),
                ));
            }
            bytes.push((
                name.clone(),
                shape.clone(),
                values.iter().flat_map(|v| v.to_le_bytes()).collect(),
            ));
        }
        let views = bytes
            .iter()
            .map(|(n, s, b)| TensorView::new(StDtype::F32, s.clone(), b).map(|v| (n.clone(), v)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| cerr(dir, e.to_string()))?;
        let meta =
            std::collections::HashMap::from([("format".to_string(), "closedloop".to_string())]);
        let st = safetensors::serialize(views, Some(meta)).map_err(|e| cerr(dir, e.to_string()))?;
        let out = AtomicDir::create(dir, true)?;
        let json = |v: &serde_json::Value| {
            serde_json::to_vec_pretty(v).map_err(|e| cerr(dir, e.to_string()))
        };
        write_file(&out.path().join(WEIGHTS_FILE), &st)?;
        write_file(&out.path().join("config.json"), &json(config)?)?;
        write_file(&out.path().join("metrics.json"), &json(metrics)?)?;
        out.commit()
    }

    fn read_json(dir: &Path, file: &'static str) -> Result<serde_json::Value, DataError> {
        let path = dir.join(file);
        let text = std::fs::read_to_string(&path).map_err(|_| DataError::Missing {
            what: file,
            path: path.clone(),
        })?;
        serde_json::from_str(&text).map_err(|e| DataError::Json {
            path,
            message: e.to_string(),
        })
    }

    /// Reads only `config.json` of the checkpoint folder `dir` (e.g. to learn its kind
    /// before loading it as that kind).
    pub fn load_config(dir: &Path) -> Result<serde_json::Value, DataError> {
        if !dir.is_dir() {
            return Err(DataError::Missing {
                what: "checkpoint folder",
                path: dir.to_path_buf(),
            });
        }
        Self::read_json(dir, "config.json")
    }

    /// Reads every tensor (f32 only), the config and the metrics.
    pub fn load(dir: &Path) -> Result<Self, DataError> {
        if !dir.is_dir() {
            return Err(DataError::Missing {
                what: "checkpoint folder",
                path: dir.to_path_buf(),
            });
        }
        let path = dir.join(WEIGHTS_FILE);
        let bytes = std::fs::read(&path).map_err(|_| DataError::Missing {
            what: WEIGHTS_FILE,
            path: path.clone(),
        })?;
        let st = SafeTensors::deserialize(&bytes)
            .map_err(|e| cerr(dir, format!("{WEIGHTS_FILE}: {e}")))?;
        let mut tensors = BTreeMap::new();
        for (name, view) in st.tensors() {
            if view.dtype() != StDtype::F32 {
                return Err(cerr(
                    dir,
                    format!(
                        "tensor '{name}' is {:?}; only F32 is supported",
                        view.dtype()
                    ),
                ));
            }
            let values: Vec<f32> = view
                .data()
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect();
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                let count = values.iter().filter(|v| !v.is_finite()).count();
                return Err(cerr(
                    dir,
                    format!(
                        "tensor '{name}' holds {count} non-finite value(s) (the first, {}, at \
                         flat index {i}): the run that wrote it diverged",
                        values[i]
                    ),
                ));
            }
            tensors.insert(name, (view.shape().to_vec(), values));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            tensors,
            config: Self::read_json(dir, "config.json")?,
            metrics: Self::read_json(dir, "metrics.json")?,
        })
    }

    /// Loads and checks that the tensors are exactly `expected` (names and shapes).
    pub fn load_expecting(dir: &Path, expected: &[TensorSpec]) -> Result<Self, DataError> {
        let ck = Self::load(dir)?;
        ck.check(expected)?;
        Ok(ck)
    }

    /// Compares the tensors with `expected`; the error lists every difference.
    pub fn check(&self, expected: &[TensorSpec]) -> Result<(), DataError> {
        let mut problems = Vec::new();
        for e in expected {
            match self.tensors.get(&e.name) {
                None => problems.push(format!("missing tensor '{}' {:?}", e.name, e.shape)),
                Some((shape, _)) if *shape != e.shape => problems.push(format!(
                    "tensor '{}' has shape {shape:?}, expected {:?}",
                    e.name, e.shape
                )),
                _ => {}
            }
        }
        for name in self.tensors.keys() {
            if !expected.iter().any(|e| &e.name == name) {
                problems.push(format!("unexpected tensor '{name}'"));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(cerr(&self.dir, problems.join("; ")))
        }
    }

    /// Names and shapes of the tensors.
    pub fn specs(&self) -> Vec<TensorSpec> {
        self.tensors
            .iter()
            .map(|(n, (s, _))| TensorSpec {
                name: n.clone(),
                shape: s.clone(),
            })
            .collect()
    }

    /// Total number of parameters.
    pub fn num_parameters(&self) -> usize {
        self.tensors.values().map(|(_, v)| v.len()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_mismatch_errors() {
        let root = tempfile::tempdir().expect("tempdir");
        let dir = root.path().join("run1");
        let mut t = BTreeMap::new();
        t.insert(
            "fc.weight".to_string(),
            (vec![2, 3], vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
        );
        t.insert("fc.bias".to_string(), (vec![2], vec![0.5, -0.5]));
        Checkpoint::save(
            &dir,
            &t,
            &serde_json::json!({"hidden": 3}),
            &serde_json::json!({"loss": 0.1}),
        )
        .expect("save");
        let ck = Checkpoint::load(&dir).expect("load");
        assert_eq!(ck.tensors, t);
        assert_eq!(ck.config["hidden"], 3);
        let wrong = [
            TensorSpec {
                name: "fc.weight".into(),
                shape: vec![3, 2],
            },
            TensorSpec {
                name: "fc.scale".into(),
                shape: vec![2],
            },
        ];
        let e = Checkpoint::load_expecting(&dir, &wrong)
            .expect_err("must be rejected")
            .to_string();
        assert!(
            e.contains("fc.weight")
                && e.contains("[3, 2]")
                && e.contains("missing tensor 'fc.scale'")
                && e.contains("unexpected tensor 'fc.bias'"),
            "{e}"
        );
        let bad = BTreeMap::from([("x".to_string(), (vec![2], vec![1.0]))]);
        assert!(
            Checkpoint::save(
                &root.path().join("bad"),
                &bad,
                &serde_json::json!({}),
                &serde_json::json!({})
            )
            .is_err()
        );
        assert!(!root.path().join("bad").exists(), "no partial checkpoint");
    }
}
