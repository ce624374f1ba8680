//! Moving numbers between host vectors and tensors, with the shape checks every input
//! boundary needs.

use crate::NetsError;
use burn::tensor::{Device, Tensor, TensorData};

/// A `[rows, cols]` tensor from row-major f64 rows (all rows must have `cols` entries).
pub fn matrix(rows: &[Vec<f64>], cols: usize, device: &Device) -> Result<Tensor<2>, NetsError> {
    let mut flat = Vec::with_capacity(rows.len() * cols);
    for (i, r) in rows.iter().enumerate() {
        if r.len() != cols {
            return Err(NetsError::Shape {
                what: format!("row {i}"),
                expected: format!("[{cols}]"),
                got: vec![r.len()],
            });
        }
        flat.extend(r.iter().map(|&v| v as f32));
    }
    Ok(Tensor::from_data(
        TensorData::new(flat, [rows.len(), cols]),
        device,
    ))
}

/// A tensor of `shape` from row-major f32 values.
pub fn tensor<const D: usize>(
    values: Vec<f32>,
    shape: [usize; D],
    device: &Device,
) -> Result<Tensor<D>, NetsError> {
    if values.len() != shape.iter().product::<usize>() {
        return Err(NetsError::Shape {
            what: "tensor data".into(),
            expected: format!("{shape:?}"),
            got: vec![values.len()],
        });
    }
    Ok(Tensor::from_data(TensorData::new(values, shape), device))
}

/// The values of a tensor, row-major.
pub fn values<const D: usize>(t: Tensor<D>) -> Result<Vec<f32>, NetsError> {
    t.try_into_vec_as::<f32>()
        .map_err(|e| NetsError::Read(format!("{e:?}")))
}

/// A `[rows, cols]` tensor read back as f64 rows.
pub fn rows(t: Tensor<2>) -> Result<Vec<Vec<f64>>, NetsError> {
    let [_, cols] = t.dims();
    let v = values(t)?;
    Ok(v.chunks(cols.max(1))
        .map(|c| c.iter().map(|&x| f64::from(x)).collect())
        .collect())
}

/// Checks that `t` has exactly `expected` dims; `what` names the input in the error.
pub fn expect_dims<const D: usize>(
    what: &str,
    t: &Tensor<D>,
    expected: [Option<usize>; D],
) -> Result<(), NetsError> {
    let got = t.dims();
    let ok = got
        .iter()
        .zip(expected.iter())
        .all(|(g, e)| e.is_none_or(|e| e == *g));
    if ok {
        Ok(())
    } else {
        let words: Vec<String> = expected
            .iter()
            .map(|e| e.map_or("_".to_string(), |v| v.to_string()))
            .collect();
        Err(NetsError::Shape {
            what: what.to_string(),
            expected: format!("[{}]", words.join(", ")),
            got: got.to_vec(),
        })
    }
}

/// Errors when any value of `t` is NaN or infinite.
pub fn check_finite<const D: usize>(what: &str, t: &Tensor<D>) -> Result<(), NetsError> {
    let all_finite = t.clone().is_finite().all().into_scalar::<bool>();
    if all_finite {
        Ok(())
    } else {
        Err(NetsError::NonFinite(what.to_string()))
    }
}
