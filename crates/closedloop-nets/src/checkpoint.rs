//! Module parameters as named f32 tensors with PyTorch's names and layouts, and back.
//!
//! Names are the module paths joined by dots (`stages.0.weight`, `policy.1.bias`); Linear
//! weights are transposed to PyTorch's `[out, in]` (Burn stores `[in, out]`), conv weights
//! are already `[out, in, kh, kw]`. Writing the map to disk (safetensors + config.json) is
//! `closedloop-data`'s `Checkpoint`; this module does no I/O.
//!
//! Loading is strict: every missing, unexpected and mis-shaped tensor is reported by name
//! and nothing is applied unless all of them match.

use crate::NetsError;
use burn::module::Module;
use burn::store::{BurnToPyTorchAdapter, ModuleSnapshot, PyTorchToBurnAdapter, bridge};
use burn::tensor::TensorData;
use std::collections::BTreeMap;

/// Named tensors: name → (shape, row-major values).
pub type NamedTensors = BTreeMap<String, (Vec<usize>, Vec<f32>)>;

/// The module's parameters under PyTorch-style names and layouts.
pub fn named_tensors<M: Module + ModuleSnapshot>(module: &M) -> Result<NamedTensors, NetsError> {
    let mut out = BTreeMap::new();
    for t in module.collect(None, Some(Box::new(BurnToPyTorchAdapter)), false) {
        let name = t.name.clone();
        let data = bridge::into_data(t).map_err(|e| NetsError::Read(format!("{name}: {e:?}")))?;
        let shape = data.shape().to_vec();
        let values = data
            .convert::<f32>()
            .try_to_vec::<f32>()
            .map_err(|e| NetsError::Read(format!("{name}: {e:?}")))?;
        out.insert(name, (shape, values));
    }
    Ok(out)
}

/// Names and shapes the module expects (PyTorch layout), for error messages and checks.
pub fn expected_shapes<M: Module + ModuleSnapshot>(
    module: &M,
) -> Result<BTreeMap<String, Vec<usize>>, NetsError> {
    // Shapes come from the collected tensors' metadata; their data is never read.
    Ok(module
        .collect(None, Some(Box::new(BurnToPyTorchAdapter)), false)
        .into_iter()
        .map(|t| (t.name.clone(), t.shape.to_vec()))
        .collect())
}

/// Loads `tensors` (PyTorch names and layouts) into `module`, or lists every mismatch.
pub fn load_named<M: Module + ModuleSnapshot>(
    mut module: M,
    tensors: &NamedTensors,
) -> Result<M, NetsError> {
    let expected = expected_shapes(&module)?;
    let mut problems = Vec::new();
    for (name, shape) in &expected {
        match tensors.get(name) {
            None => problems.push(format!("missing tensor '{name}' {shape:?}")),
            Some((s, _)) if s != shape => problems.push(format!(
                "tensor '{name}' has shape {s:?}, the model expects {shape:?}"
            )),
            Some((s, v)) if s.iter().product::<usize>() != v.len() => problems.push(format!(
                "tensor '{name}': shape {s:?} but {} values",
                v.len()
            )),
            _ => {}
        }
    }
    for name in tensors.keys() {
        if !expected.contains_key(name) {
            problems.push(format!("unexpected tensor '{name}'"));
        }
    }
    if !problems.is_empty() {
        return Err(NetsError::Checkpoint(problems.join("; ")));
    }
    if let Some((name, _)) = tensors
        .iter()
        .find(|(_, (_, v))| v.iter().any(|x| !x.is_finite()))
    {
        return Err(NetsError::NonFinite(format!("checkpoint tensor '{name}'")));
    }
    let packs = tensors
        .iter()
        .map(|(name, (shape, values))| {
            bridge::from_data(
                TensorData::new(values.clone(), shape.clone()),
                name.clone(),
                None,
            )
        })
        .collect();
    let result = module.apply(packs, None, Some(Box::new(PyTorchToBurnAdapter)), false);
    if !result.errors.is_empty() || !result.missing.is_empty() || !result.unused.is_empty() {
        return Err(NetsError::Checkpoint(format!("{result}")));
    }
    Ok(module)
}
