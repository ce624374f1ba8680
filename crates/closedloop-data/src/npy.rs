//! NumPy `.npy` files (format version 1.0, little-endian float64, C order): how benchmark
//! inputs are handed to the NumPy reference implementations, written atomically.

use crate::DataError;
use crate::atomic::write_file;
use std::path::Path;

const MAGIC: &[u8] = b"\x93NUMPY";

/// Writes `values` with `shape` as a float64 `.npy` file.
pub fn write_npy(path: &Path, shape: &[usize], values: &[f64]) -> Result<(), DataError> {
    if shape.iter().product::<usize>() != values.len() {
        return Err(DataError::Usage(format!(
            "npy {}: shape {shape:?} but {} values",
            path.display(),
            values.len()
        )));
    }
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let tuple = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {tuple}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len() + 8 * values.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&[1, 0]);
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for v in values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    write_file(path, &bytes)
}

/// Reads a float64 C-order `.npy` file written by [`write_npy`] (or NumPy): shape, values.
pub fn read_npy(path: &Path) -> Result<(Vec<usize>, Vec<f64>), DataError> {
    let bad = |m: &str| DataError::Usage(format!("npy {}: {m}", path.display()));
    let bytes = std::fs::read(path).map_err(|e| bad(&e.to_string()))?;
    if bytes.len() < 10 || &bytes[..6] != MAGIC || bytes[6] != 1 {
        return Err(bad("not a version-1 .npy file"));
    }
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + len]).map_err(|_| bad("header not UTF-8"))?;
    if !header.contains("'<f8'") || header.contains("'fortran_order': True") {
        return Err(bad("only little-endian float64 in C order is supported"));
    }
    let start = header.find("'shape': (").ok_or_else(|| bad("no shape"))? + 10;
    let end = start + header[start..].find(')').ok_or_else(|| bad("bad shape"))?;
    let shape: Vec<usize> = header[start..end]
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().map_err(|_| bad("bad shape")))
        .collect::<Result<_, _>>()?;
    let data = &bytes[10 + len..];
    let n: usize = shape.iter().product();
    if data.len() != 8 * n {
        return Err(bad("data length does not match the shape"));
    }
    let values = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    Ok((shape, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let dir = tempfile::tempdir().expect("tmp");
        let p = dir.path().join("a.npy");
        let v: Vec<f64> = (0..24).map(|i| i as f64 * 0.5).collect();
        write_npy(&p, &[2, 3, 4], &v).expect("write");
        let bytes = std::fs::read(&p).expect("read");
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        assert_eq!(read_npy(&p).expect("read"), (vec![2, 3, 4], v));
        assert!(write_npy(&p, &[5], &[1.0]).is_err());
    }
}
