//! Time-varying linear-Gaussian (TVLG) controllers p(u_t | x_t) = N(K_t x_t + k_t, C_t)
//! (thesis Sec. 2.3.1, 3.3). A sampled action is u = K x + k + L ε with C = L Lᵀ and
//! ε ~ N(0, I); the ε of every rollout is stored so that PILQR can re-evaluate what the
//! same rollout would have done under another controller (Sec. 3.4.3, Eq. 3.7).
//!
//! Covariances are kept above `min_variance` (see [`crate::spd`]); the Cholesky factor and
//! inverse are recomputed whenever a covariance is set.

use crate::spd::{cholesky_jitter, floor_eigenvalues, inverse_spd};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// A TVLG controller over T steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tvlg {
    /// Feedback gains K_t, du×dx.
    pub gains: Vec<DMatrix<f64>>,
    /// Feed-forward terms k_t, du.
    pub offsets: Vec<DVector<f64>>,
    covs: Vec<DMatrix<f64>>,
    #[serde(skip)]
    chols: Vec<DMatrix<f64>>,
    #[serde(skip)]
    invs: Vec<DMatrix<f64>>,
}

impl Tvlg {
    /// K = 0, k = `offset`, C = `variance`·I at every step.
    pub fn constant(horizon: usize, dx: usize, offset: &[f64], variance: f64) -> Self {
        let du = offset.len();
        let mut c = Self {
            gains: vec![DMatrix::zeros(du, dx); horizon],
            offsets: vec![DVector::from_column_slice(offset); horizon],
            covs: Vec::new(),
            chols: Vec::new(),
            invs: Vec::new(),
        };
        c.set_covariances(vec![DMatrix::identity(du, du) * variance; horizon], 0.0);
        c
    }

    /// A controller from its parts; covariances are floored at `min_variance`.
    pub fn new(
        gains: Vec<DMatrix<f64>>,
        offsets: Vec<DVector<f64>>,
        covs: Vec<DMatrix<f64>>,
        min_variance: f64,
    ) -> Self {
        let mut c = Self {
            gains,
            offsets,
            covs: Vec::new(),
            chols: Vec::new(),
            invs: Vec::new(),
        };
        c.set_covariances(covs, min_variance);
        c
    }

    /// Rebuilds the cached factors (after deserialisation).
    pub fn refresh(&mut self) {
        let covs = std::mem::take(&mut self.covs);
        self.set_covariances(covs, 0.0);
    }

    /// Sets all covariances (floored at `min_variance`) and their factors.
    pub fn set_covariances(&mut self, covs: Vec<DMatrix<f64>>, min_variance: f64) {
        self.covs = covs
            .iter()
            .map(|c| {
                if min_variance > 0.0 {
                    floor_eigenvalues(c, min_variance)
                } else {
                    crate::spd::symmetrize(c)
                }
            })
            .collect();
        self.chols = self.covs.iter().map(|c| cholesky_jitter(c).0.l()).collect();
        self.invs = self.covs.iter().map(inverse_spd).collect();
    }

    /// Number of steps T.
    pub fn horizon(&self) -> usize {
        self.gains.len()
    }
    /// State dimension.
    pub fn dx(&self) -> usize {
        self.gains.first().map_or(0, |k| k.ncols())
    }
    /// Action dimension.
    pub fn du(&self) -> usize {
        self.offsets.first().map_or(0, |k| k.len())
    }
    /// C_t.
    pub fn cov(&self, t: usize) -> &DMatrix<f64> {
        &self.covs[t]
    }
    /// All C_t.
    pub fn covs(&self) -> &[DMatrix<f64>] {
        &self.covs
    }
    /// L_t with C_t = L_t L_tᵀ (lower triangular).
    pub fn chol(&self, t: usize) -> &DMatrix<f64> {
        &self.chols[t]
    }
    /// log det C_t, from the cached factor.
    pub fn log_det_cov(&self, t: usize) -> f64 {
        2.0 * self.chols[t].diagonal().iter().map(|d| d.ln()).sum::<f64>()
    }
    /// C_t⁻¹.
    pub fn inv_cov(&self, t: usize) -> &DMatrix<f64> {
        &self.invs[t]
    }

    /// The mean action K_t x + k_t.
    pub fn mean_action(&self, t: usize, x: &[f64]) -> DVector<f64> {
        &self.gains[t] * DVector::from_column_slice(x) + &self.offsets[t]
    }

    /// The action for noise realisation `eps` (standard normal): K_t x + k_t + L_t ε.
    pub fn action(&self, t: usize, x: &[f64], eps: &[f64]) -> DVector<f64> {
        self.mean_action(t, x) + &self.chols[t] * DVector::from_column_slice(eps)
    }

    /// Flattened arrays for checkpoints: `K` [T,du,dx], `k` [T,du], `C` [T,du,du]
    /// (row-major).
    pub fn to_arrays(&self) -> Vec<(&'static str, Vec<usize>, Vec<f64>)> {
        let (t, dx, du) = (self.horizon(), self.dx(), self.du());
        vec![
            (
                "K",
                vec![t, du, dx],
                self.gains.iter().flat_map(row_major).collect(),
            ),
            (
                "k",
                vec![t, du],
                self.offsets
                    .iter()
                    .flat_map(|k| k.as_slice().to_vec())
                    .collect(),
            ),
            (
                "C",
                vec![t, du, du],
                self.covs.iter().flat_map(row_major).collect(),
            ),
        ]
    }

    /// Rebuilds a controller from [`Tvlg::to_arrays`]' layout.
    pub fn from_arrays(
        t: usize,
        dx: usize,
        du: usize,
        k_gain: &[f64],
        k: &[f64],
        c: &[f64],
    ) -> Self {
        let gains = (0..t)
            .map(|i| DMatrix::from_row_slice(du, dx, &k_gain[i * du * dx..(i + 1) * du * dx]))
            .collect();
        let offsets = (0..t)
            .map(|i| DVector::from_column_slice(&k[i * du..(i + 1) * du]))
            .collect();
        let covs = (0..t)
            .map(|i| DMatrix::from_row_slice(du, du, &c[i * du * du..(i + 1) * du * du]))
            .collect();
        Self::new(gains, offsets, covs, 0.0)
    }
}

/// The entries of `m` row by row (nalgebra stores columns; checkpoints and `.npy` files
/// are row-major).
pub fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn action_is_mean_plus_scaled_noise() {
        let mut c = Tvlg::constant(3, 2, &[0.5], 4.0);
        c.gains[1] = DMatrix::from_row_slice(1, 2, &[1.0, -1.0]);
        let u = c.action(1, &[2.0, 1.0], &[0.5]);
        assert!((u[0] - (1.0 + 0.5 + 2.0 * 0.5)).abs() < 1e-12);
    }

    #[test]
    fn arrays_round_trip() {
        let mut c = Tvlg::constant(2, 3, &[0.1, 0.2], 1.0);
        c.gains[0] = DMatrix::from_row_slice(2, 3, &[1., 2., 3., 4., 5., 6.]);
        let a = c.to_arrays();
        let back = Tvlg::from_arrays(2, 3, 2, &a[0].2, &a[1].2, &a[2].2);
        assert_eq!(back.gains, c.gains);
        assert_eq!(back.offsets, c.offsets);
        assert_eq!(back.covs(), c.covs());
    }
}
