//! Orthogonal matching pursuit (thesis Sec. 4.3.2; Pati et al. 1993), the sparse coder of
//! HMP: for a signal y and a dictionary D of unit-norm codewords, greedily pick the
//! codeword best correlated with the residual, re-fit y on all picked codewords by least
//! squares (the orthogonal projection), and stop after K codewords.
//!
//! This is Batch-OMP (Rubinstein, Zibulevsky & Elad 2008): the Gram matrix G = DᵀD is
//! computed once per dictionary and the least-squares fit is updated through a growing
//! Cholesky factor of G restricted to the picked codewords, so one code costs O(MK + K³)
//! after the O(HM) correlation Dᵀy. It stops early when the residual is (numerically)
//! zero or the next codeword is linearly dependent on those already picked.
//!
//! Not here: the dictionary update (see `ksvd`), error-targeted OMP.

use crate::TactileError;
use nalgebra::{DMatrix, DVector};

/// A sparse code: the picked codewords in pick order and their coefficients.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SparseCode {
    /// Codeword indices, in the order OMP picked them.
    pub atoms: Vec<usize>,
    /// The least-squares coefficient of each picked codeword.
    pub values: Vec<f64>,
}

impl SparseCode {
    /// The dense code of length `m`.
    pub fn dense(&self, m: usize) -> DVector<f64> {
        let mut x = DVector::zeros(m);
        for (&a, &v) in self.atoms.iter().zip(&self.values) {
            x[a] += v;
        }
        x
    }
}

/// A dictionary prepared for OMP: its codewords (columns, unit norm) and their Gram matrix.
#[derive(Debug, Clone)]
pub struct OmpCoder {
    d: DMatrix<f64>,
    dt: DMatrix<f64>,
    gram: DMatrix<f64>,
}

/// Squared pivots below this (relative to a codeword's unit norm) mean the codeword lies in
/// the span of those already picked.
const DEPENDENT: f64 = 1e-10;

impl OmpCoder {
    /// Prepares `d` (H × M, columns of unit norm).
    pub fn new(d: &DMatrix<f64>) -> Result<Self, TactileError> {
        if d.ncols() == 0 || d.nrows() == 0 {
            return Err(TactileError::Config("an empty dictionary".into()));
        }
        for (m, col) in d.column_iter().enumerate() {
            let n = col.norm();
            if (n - 1.0).abs() > 1e-6 {
                return Err(TactileError::Config(format!(
                    "codeword {m} has norm {n:.6}, not 1"
                )));
            }
        }
        let dt = d.transpose();
        Ok(Self {
            gram: &dt * d,
            dt,
            d: d.clone(),
        })
    }

    /// Codeword length H.
    pub fn patch_len(&self) -> usize {
        self.d.nrows()
    }

    /// Number of codewords M.
    pub fn atoms(&self) -> usize {
        self.d.ncols()
    }

    /// The dictionary, H × M.
    pub fn dictionary(&self) -> &DMatrix<f64> {
        &self.d
    }

    /// The code of `y` (length H) with at most `k` non-zeros.
    pub fn encode(&self, y: &[f64], k: usize) -> Result<SparseCode, TactileError> {
        if y.len() != self.patch_len() {
            return Err(TactileError::PatchSize {
                dictionary: self.patch_len(),
                patches: y.len(),
            });
        }
        let alpha0 = &self.dt * DVector::from_column_slice(y);
        Ok(self.encode_correlations(&alpha0, y.iter().map(|v| v * v).sum(), k))
    }

    /// Codes of every column of `y` (H × N): M × N, dense.
    pub fn encode_all(&self, y: &DMatrix<f64>, k: usize) -> Result<DMatrix<f64>, TactileError> {
        if y.nrows() != self.patch_len() {
            return Err(TactileError::PatchSize {
                dictionary: self.patch_len(),
                patches: y.nrows(),
            });
        }
        let alpha = &self.dt * y;
        let mut x = DMatrix::zeros(self.atoms(), y.ncols());
        for i in 0..y.ncols() {
            let e0 = y.column(i).norm_squared();
            let code = self.encode_correlations(&alpha.column(i).into_owned(), e0, k);
            for (&a, &v) in code.atoms.iter().zip(&code.values) {
                x[(a, i)] = v;
            }
        }
        Ok(x)
    }

    /// Batch-OMP from the correlations α⁰ = Dᵀy and the signal's energy ‖y‖².
    fn encode_correlations(&self, alpha0: &DVector<f64>, energy: f64, k: usize) -> SparseCode {
        let m = self.atoms();
        let k = k.min(m).min(self.patch_len());
        let mut picked: Vec<usize> = Vec::with_capacity(k);
        // Lower-triangular Cholesky factor of G[picked, picked], row-major k × k.
        let mut l = vec![0.0; k * k];
        let mut alpha = alpha0.clone();
        let mut gamma: Vec<f64> = Vec::new();
        let tiny = 1e-24 * energy.max(1e-300);
        while picked.len() < k {
            // The residual's correlations are α⁰ − G γ; picked ones are zero in exact
            // arithmetic, so they are skipped explicitly.
            let Some((j, best)) = (0..m)
                .filter(|j| !picked.contains(j))
                .map(|j| (j, alpha[j].abs()))
                .max_by(|a, b| a.1.total_cmp(&b.1))
            else {
                break;
            };
            if best * best <= tiny {
                break;
            }
            let n = picked.len();
            // New row of L: solve L[..n,..n] w = G[picked, j].
            let mut w = vec![0.0; n];
            for r in 0..n {
                let mut s = self.gram[(picked[r], j)];
                for c in 0..r {
                    s -= l[r * k + c] * w[c];
                }
                w[r] = s / l[r * k + r];
            }
            let pivot = 1.0 - w.iter().map(|v| v * v).sum::<f64>();
            if pivot <= DEPENDENT {
                break;
            }
            for (c, wc) in w.iter().enumerate() {
                l[n * k + c] = *wc;
            }
            l[n * k + n] = pivot.sqrt();
            picked.push(j);
            gamma = cholesky_solve(&l, k, picked.len(), |r| alpha0[picked[r]]);
            for (i, a) in alpha.iter_mut().enumerate() {
                let beta: f64 = picked
                    .iter()
                    .zip(&gamma)
                    .map(|(&p, g)| self.gram[(i, p)] * g)
                    .sum();
                *a = alpha0[i] - beta;
            }
        }
        SparseCode {
            atoms: picked,
            values: gamma,
        }
    }
}

/// Solves L Lᵀ x = b for the leading n × n block of the row-major factor `l` (stride k).
fn cholesky_solve(l: &[f64], k: usize, n: usize, b: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut z = vec![0.0; n];
    for r in 0..n {
        let mut s = b(r);
        for c in 0..r {
            s -= l[r * k + c] * z[c];
        }
        z[r] = s / l[r * k + r];
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let mut s = z[r];
        for c in r + 1..n {
            s -= l[c * k + r] * x[c];
        }
        x[r] = s / l[r * k + r];
    }
    x
}

/// Columns of `d` scaled to unit norm; a zero column becomes the first basis vector.
pub fn normalise_columns(d: &mut DMatrix<f64>) {
    for mut col in d.column_iter_mut() {
        let n = col.norm();
        if n > 1e-12 {
            col /= n;
        } else {
            col.fill(0.0);
            col[0] = 1.0;
        }
    }
}

#[cfg(test)]
#[path = "omp_tests.rs"]
mod tests;
