//! Loading torchvision's ImageNet Inception-v3 weights (a `.pth`/`.pt` state dict or a
//! `.safetensors` file the user supplies) into the TCN trunk, up to Mixed_5d.
//!
//! Every trunk tensor must be present with torchvision's name and shape; anything else in
//! the file (Mixed_6a onwards, `fc`, `AuxLogits`, `num_batches_tracked`) is skipped. A
//! missing or mis-shaped tensor is an error that lists all of them — e.g. a width multiplier
//! other than 1.0 cannot take these weights.

use super::InceptionTrunk;
use crate::NetsError;
use crate::checkpoint::{NamedTensors, expected_shapes, load_named};
use burn::store::{ModuleStore, PytorchStore, SafetensorsStore, bridge};
use std::collections::BTreeMap;
use std::path::Path;

/// Reads the tensors named in `wanted` from a torchvision file.
fn read_wanted(
    path: &Path,
    wanted: &BTreeMap<String, Vec<usize>>,
) -> Result<NamedTensors, NetsError> {
    let err = |m: String| NetsError::Checkpoint(format!("{}: {m}", path.display()));
    if !path.is_file() {
        return Err(err("no such file".into()));
    }
    let is_st = path.extension().and_then(|e| e.to_str()) == Some("safetensors");
    let all = if is_st {
        SafetensorsStore::from_file(path)
            .get_all_tensors()
            .cloned()
            .map_err(|e| err(format!("{e}")))?
    } else {
        let mut store = PytorchStore::from_file(path);
        match store.get_all_tensors() {
            Ok(t) if t.keys().any(|k| k.starts_with("Conv2d_1a_3x3")) => t.clone(),
            _ => PytorchStore::from_file(path)
                .with_top_level_key("state_dict")
                .get_all_tensors()
                .cloned()
                .map_err(|e| err(format!("{e}")))?,
        }
    };
    let mut out = NamedTensors::new();
    for (name, t) in all.iter().filter(|(n, _)| wanted.contains_key(*n)) {
        let data = bridge::to_data(t).map_err(|e| err(format!("{name}: {e:?}")))?;
        let shape = data.shape().to_vec();
        let values = data
            .convert::<f32>()
            .try_to_vec::<f32>()
            .map_err(|e| err(format!("{name}: {e:?}")))?;
        out.insert(name.clone(), (shape, values));
    }
    Ok(out)
}

/// The trunk with torchvision's Inception-v3 weights from `path`.
pub fn load_inception_v3(trunk: InceptionTrunk, path: &Path) -> Result<InceptionTrunk, NetsError> {
    let wanted = expected_shapes(&trunk)?;
    let tensors = read_wanted(path, &wanted)?;
    load_named(trunk, &tensors).map_err(|e| match e {
        NetsError::Checkpoint(m) => NetsError::Checkpoint(format!(
            "{} is not torchvision's Inception-v3 up to Mixed_5d at this width: {m}",
            path.display()
        )),
        other => other,
    })
}
