//! Conjugate gradient for A x = b with A symmetric positive definite, given only products
//! A v (TRPO's Fisher-vector products; Schulman et al. 2015, Appendix C).

/// Approximately solves A x = b in at most `iterations` steps, stopping when the squared
/// residual norm drops below `tolerance`.
pub fn conjugate_gradient(
    mut product: impl FnMut(&[f64]) -> Vec<f64>,
    b: &[f64],
    iterations: usize,
    tolerance: f64,
) -> Vec<f64> {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut x = vec![0.0; b.len()];
    let mut r = b.to_vec();
    let mut p = b.to_vec();
    let mut rr = dot(&r, &r);
    for _ in 0..iterations {
        if rr < tolerance {
            break;
        }
        let ap = product(&p);
        let pap = dot(&p, &ap);
        if pap <= 0.0 || !pap.is_finite() {
            break;
        }
        let alpha = rr / pap;
        for i in 0..x.len() {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        let rr_new = dot(&r, &r);
        let beta = rr_new / rr;
        for i in 0..p.len() {
            p[i] = r[i] + beta * p[i];
        }
        rr = rr_new;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// On an SPD matrix A = MᵀM + I, n iterations solve A x = b.
        #[test]
        fn solves_spd_systems(m in proptest::collection::vec(-2.0f64..2.0, 16), b in proptest::collection::vec(-3.0f64..3.0, 4)) {
            let n = 4;
            let a: Vec<f64> = (0..n * n)
                .map(|k| {
                    let (i, j) = (k / n, k % n);
                    (0..n).map(|l| m[l * n + i] * m[l * n + j]).sum::<f64>() + f64::from(u8::from(i == j))
                })
                .collect();
            let prod = |v: &[f64]| (0..n).map(|i| (0..n).map(|j| a[i * n + j] * v[j]).sum()).collect();
            let x = conjugate_gradient(prod, &b, 20, 1e-20);
            for i in 0..n {
                let ax: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum();
                prop_assert!((ax - b[i]).abs() < 1e-6);
            }
        }
    }
}
