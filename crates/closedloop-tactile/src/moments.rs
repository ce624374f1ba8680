//! Per-feature mean and standard deviation, and the standardisation z = (x − mean) / scale
//! that the SVM and the general policy apply to their inputs (and the policy to its
//! targets); PCA centres with the same means.

/// Column means of the rows `x` (all of one length, at least one row).
pub(crate) fn column_means(x: &[Vec<f64>]) -> Vec<f64> {
    let n = x.len() as f64;
    let d = x.first().map_or(0, Vec::len);
    (0..d)
        .map(|j| x.iter().map(|r| r[j]).sum::<f64>() / n)
        .collect()
}

/// Column means and standard deviations of the rows `x`; a constant column gets scale 1 so
/// that standardising it gives zeros.
pub(crate) fn column_moments(x: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let n = x.len() as f64;
    let mean = column_means(x);
    let scale = (0..mean.len())
        .map(|j| {
            let v = x.iter().map(|r| (r[j] - mean[j]).powi(2)).sum::<f64>() / n;
            if v > 1e-24 { v.sqrt() } else { 1.0 }
        })
        .collect();
    (mean, scale)
}

/// (x − mean) / scale, element-wise.
pub(crate) fn standardise(x: &[f64], mean: &[f64], scale: &[f64]) -> Vec<f64> {
    x.iter()
        .zip(mean)
        .zip(scale)
        .map(|((v, m), s)| (v - m) / s)
        .collect()
}
