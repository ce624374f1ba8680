//! K-SVD dictionary learning (thesis Sec. 4.3.2; Aharon, Elad & Bruckstein 2006): find M
//! unit-norm codewords D and K-sparse codes X minimising ‖Y − DX‖²_F, alternating
//!
//! 1. sparse coding: every column of Y coded by OMP against the current D (`omp`);
//! 2. dictionary update, one codeword at a time: with E the residual of the patches that
//!    use codeword m, computed without it, the codeword and its coefficients become the
//!    best rank-1 approximation of E (its leading singular pair), so the codeword stays of
//!    unit norm and the support of X is kept.
//!
//! The leading left singular vector of E (H × |ω|, H small) is the top eigenvector of the
//! H × H matrix EEᵀ, and the coefficients are Eᵀu. A codeword no patch uses is replaced by
//! the patch worst reconstructed so far (normalised), the usual K-SVD remedy, and so is
//! the second of two codewords closer than |cos| 0.99 (Rubinstein's "clear dictionary").
//!
//! Not here: the thesis' remark that the dictionary step "can be performed using gradient
//! descent" — K-SVD's exact rank-1 update is used instead; online / mini-batch variants.

use crate::TactileError;
use crate::omp::{OmpCoder, normalise_columns};
use closedloop_core::seed::rng_from_seed;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// K-SVD settings; the defaults are those of our ST-HMP features.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KsvdConfig {
    /// Codewords M.
    pub atoms: usize,
    /// Sparsity K: non-zeros per code.
    pub sparsity: usize,
    /// Alternations of coding and dictionary update.
    pub iterations: usize,
    /// Seed of the initial dictionary (distinct training patches, normalised).
    pub seed: u64,
}

impl Default for KsvdConfig {
    fn default() -> Self {
        Self {
            atoms: 32,
            sparsity: 3,
            iterations: 10,
            seed: 0,
        }
    }
}

/// A learned dictionary with its training history.
#[derive(Debug, Clone)]
pub struct LearnedDictionary {
    /// The coder of the final dictionary.
    pub coder: OmpCoder,
    /// Root-mean-square reconstruction error of the training patches after each
    /// iteration's sparse coding (so entry i is the error of dictionary i).
    pub rmse: Vec<f64>,
}

/// Learns a dictionary on the columns of `y` (H × N patches).
pub fn learn(y: &DMatrix<f64>, cfg: &KsvdConfig) -> Result<LearnedDictionary, TactileError> {
    let (h, n) = y.shape();
    if cfg.atoms == 0 || cfg.sparsity == 0 {
        return Err(TactileError::Config(
            "K-SVD needs at least one codeword and a sparsity of at least 1".into(),
        ));
    }
    if h == 0 || n < cfg.atoms {
        return Err(TactileError::Config(format!(
            "K-SVD of {} codewords needs at least as many patches; got {n} of length {h}",
            cfg.atoms
        )));
    }
    let mut d = initial(y, cfg)?;
    let mut rmse = Vec::with_capacity(cfg.iterations + 1);
    for _ in 0..cfg.iterations {
        let coder = OmpCoder::new(&d)?;
        let mut x = coder.encode_all(y, cfg.sparsity)?;
        let residual = y - &d * &x;
        rmse.push(rms(&residual));
        update_dictionary(y, &mut d, &mut x, residual);
    }
    let coder = OmpCoder::new(&d)?;
    let x = coder.encode_all(y, cfg.sparsity)?;
    rmse.push(rms(&(y - &d * &x)));
    Ok(LearnedDictionary { coder, rmse })
}

/// The first dictionary: M distinct non-zero patches drawn at random, normalised.
fn initial(y: &DMatrix<f64>, cfg: &KsvdConfig) -> Result<DMatrix<f64>, TactileError> {
    let mut order: Vec<usize> = (0..y.ncols())
        .filter(|&i| y.column(i).norm() > 1e-12)
        .collect();
    if order.len() < cfg.atoms {
        return Err(TactileError::Config(format!(
            "only {} of {} patches are non-zero; K-SVD needs {} to start from",
            order.len(),
            y.ncols(),
            cfg.atoms
        )));
    }
    order.shuffle(&mut rng_from_seed(cfg.seed));
    let mut d = DMatrix::from_fn(y.nrows(), cfg.atoms, |r, c| y[(r, order[c])]);
    normalise_columns(&mut d);
    Ok(d)
}

/// RMS over all entries of a residual Y − DX.
fn rms(residual: &DMatrix<f64>) -> f64 {
    (residual.norm_squared() / residual.len() as f64).sqrt()
}

/// One sweep of rank-1 codeword updates (keeps X's support), from the residual Y − DX.
fn update_dictionary(
    y: &DMatrix<f64>,
    d: &mut DMatrix<f64>,
    x: &mut DMatrix<f64>,
    mut residual: DMatrix<f64>,
) {
    let h = y.nrows();
    for m in 0..d.ncols() {
        let users: Vec<usize> = (0..x.ncols()).filter(|&i| x[(m, i)] != 0.0).collect();
        if users.is_empty() {
            replace_unused(&residual, y, d, m);
            continue;
        }
        // E = residual of the users with codeword m's contribution added back.
        let mut e = DMatrix::zeros(h, users.len());
        for (c, &i) in users.iter().enumerate() {
            let add = d.column(m) * x[(m, i)];
            e.set_column(c, &(residual.column(i) + add));
        }
        let u = leading_direction(&e, &d.column(m).into_owned());
        let coeffs = e.transpose() * &u;
        for (c, &i) in users.iter().enumerate() {
            let new_col = e.column(c) - &u * coeffs[c];
            residual.set_column(i, &new_col);
            x[(m, i)] = coeffs[c];
        }
        d.set_column(m, &u);
    }
    // Rubinstein's "clear dictionary" step: of two nearly equal codewords, the second is
    // wasted; it restarts from the worst-represented patch.
    for m in 1..d.ncols() {
        if (0..m).any(|k| d.column(k).dot(&d.column(m)).abs() > DUPLICATE) {
            for i in 0..x.ncols() {
                if x[(m, i)] != 0.0 {
                    let back = residual.column(i) + d.column(m) * x[(m, i)];
                    residual.set_column(i, &back);
                    x[(m, i)] = 0.0;
                }
            }
            replace_unused(&residual, y, d, m);
        }
    }
}

/// |cos| above which two codewords count as the same.
const DUPLICATE: f64 = 0.99;

/// The unit leading left singular vector of `e`, signed to agree with `previous`.
fn leading_direction(e: &DMatrix<f64>, previous: &DVector<f64>) -> DVector<f64> {
    let eig = SymmetricEigen::new(e * e.transpose());
    let top = eig.eigenvalues.imax();
    let mut u = eig.eigenvectors.column(top).into_owned();
    let n = u.norm();
    if n < 1e-12 {
        return previous.clone();
    }
    u /= n;
    if u.dot(previous) < 0.0 {
        u = -u;
    }
    u
}

/// Codeword `m` becomes the patch with the largest residual, normalised (its residual
/// is then no longer the largest, so several unused codewords take different patches).
fn replace_unused(residual: &DMatrix<f64>, y: &DMatrix<f64>, d: &mut DMatrix<f64>, m: usize) {
    let worst = (0..y.ncols())
        .map(|i| (i, residual.column(i).norm_squared()))
        .filter(|(i, _)| {
            let col = y.column(*i);
            let n = col.norm();
            n > 1e-12
                && (0..d.ncols()).all(|k| k == m || (d.column(k).dot(&col) / n).abs() < DUPLICATE)
        })
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((i, _)) = worst {
        let col = y.column(i);
        d.set_column(m, &(col / col.norm()));
    }
}

#[cfg(test)]
#[path = "ksvd_tests.rs"]
mod tests;
