//! Symmetric positive-definite matrix helpers: symmetrisation, Cholesky with escalating
//! jitter, inverses through the factor, and an eigenvalue floor. Every covariance the
//! optimisers produce passes through [`floor_eigenvalues`], which is what keeps them from
//! collapsing (the NaNs the reference implementation's users reported after ~15 PI2
//! iterations came from singular covariances).

use nalgebra::{Cholesky, DMatrix, Dyn};

/// (A + Aᵀ)/2.
pub fn symmetrize(a: &DMatrix<f64>) -> DMatrix<f64> {
    (a + a.transpose()) * 0.5
}

/// Cholesky of a symmetric matrix, or `None` if it is not (numerically) PD.
pub fn cholesky(a: &DMatrix<f64>) -> Option<Cholesky<f64, Dyn>> {
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Cholesky::new(symmetrize(a))
}

/// Cholesky of `a + λI` with λ growing from `1e-10·tr/n` ×10 until it succeeds.
/// Returns the factor and the jitter used. `a` must be finite.
pub fn cholesky_jitter(a: &DMatrix<f64>) -> (Cholesky<f64, Dyn>, f64) {
    if let Some(c) = cholesky(a) {
        return (c, 0.0);
    }
    let n = a.nrows().max(1);
    let scale = (a.trace().abs() / n as f64).max(1e-12);
    let mut lambda = 1e-10 * scale;
    loop {
        let shifted = a + DMatrix::identity(n, n) * lambda;
        if let Some(c) = cholesky(&shifted) {
            return (c, lambda);
        }
        lambda *= 10.0;
        if !lambda.is_finite() {
            // Cannot happen for a finite `a`; fall back to the identity.
            return (
                Cholesky::new(DMatrix::identity(n, n)).expect("identity is PD"),
                f64::INFINITY,
            );
        }
    }
}

/// Inverse of an SPD matrix (with jitter if needed).
pub fn inverse_spd(a: &DMatrix<f64>) -> DMatrix<f64> {
    symmetrize(&cholesky_jitter(a).0.inverse())
}

/// log det of an SPD matrix from its Cholesky factor.
pub fn log_det(chol: &Cholesky<f64, Dyn>) -> f64 {
    2.0 * chol
        .l_dirty()
        .diagonal()
        .iter()
        .map(|d| d.ln())
        .sum::<f64>()
}

/// The symmetric matrix with every eigenvalue raised to at least `min`.
pub fn floor_eigenvalues(a: &DMatrix<f64>, min: f64) -> DMatrix<f64> {
    let s = symmetrize(a);
    if s.iter().any(|v| !v.is_finite()) {
        return DMatrix::identity(s.nrows(), s.ncols()) * min;
    }
    // Fast path: A − min·I positive definite ⇔ every eigenvalue above the floor.
    let n = s.nrows();
    if Cholesky::new(&s - DMatrix::identity(n, n) * min).is_some() {
        return s;
    }
    let eig = s.clone().symmetric_eigen();
    if eig.eigenvalues.iter().all(|&e| e >= min) {
        return s;
    }
    let d = eig.eigenvalues.map(|e| e.max(min));
    symmetrize(&(&eig.eigenvectors * DMatrix::from_diagonal(&d) * eig.eigenvectors.transpose()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jitter_makes_semidefinite_factorable() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        let (c, lambda) = cholesky_jitter(&a);
        assert!(lambda > 0.0);
        assert!(c.l().iter().all(|v| v.is_finite()));
    }

    #[test]
    fn floor_raises_small_eigenvalues_only() {
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 1e-12]);
        let f = floor_eigenvalues(&a, 1e-3);
        assert!((f[(0, 0)] - 2.0).abs() < 1e-12);
        assert!((f[(1, 1)] - 1e-3).abs() < 1e-12);
        let inv = inverse_spd(&f);
        assert!(((&f * &inv) - DMatrix::identity(2, 2)).norm() < 1e-9);
        assert!((log_det(&cholesky(&f).expect("PD")) - (2.0f64 * 1e-3).ln()).abs() < 1e-9);
    }
}
