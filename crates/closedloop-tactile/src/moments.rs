//! Per-feature mean and standard deviation, the standardisation the SVM and the general
//! policy apply to their inputs (and the policy to its targets).

/// Column means and standard deviations of the rows `x` (all of one length, at least one
/// row); a constant column gets scale 1 so that standardising it gives zeros.
pub(crate) fn column_moments(x: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let n = x.len() as f64;
    let d = x.first().map_or(0, Vec::len);
    let mean: Vec<f64> = (0..d)
        .map(|j| x.iter().map(|r| r[j]).sum::<f64>() / n)
        .collect();
    let scale = (0..d)
        .map(|j| {
            let v = x.iter().map(|r| (r[j] - mean[j]).powi(2)).sum::<f64>() / n;
            if v > 1e-24 { v.sqrt() } else { 1.0 }
        })
        .collect();
    (mean, scale)
}
