//! A full-covariance Gaussian mixture fitted by EM, used as the dynamics prior (Levine &
//! Abbeel 2014): clusters of [x_t; u_t; x_{t+1}] tuples capture the locally linear modes of
//! the dynamics (free motion, contact), and the mixture's moments under one time step's
//! responsibilities give that step's normal-inverse-Wishart prior.
//!
//! EM starts from a seeded random assignment, adds `reg`·I to every covariance (so no
//! cluster collapses onto a point) and stops when the mean log-likelihood gains less than
//! `tol` per point. Clusters that lose all mass are re-seeded on the worst-explained point.

use crate::spd::{cholesky_jitter, log_det, symmetrize};
use closedloop_core::rng_from_seed;
use nalgebra::{DMatrix, DVector};
use rand::RngExt;
use rayon::prelude::*;

/// A fitted mixture.
#[derive(Debug, Clone)]
pub struct Gmm {
    /// Mixing weights, summing to one.
    pub weights: Vec<f64>,
    /// Cluster means.
    pub means: Vec<DVector<f64>>,
    /// Cluster covariances.
    pub covs: Vec<DMatrix<f64>>,
    // L⁻¹ of each covariance's Cholesky factor L, for Mahalanobis distances by GEMM.
    inv_chols: Vec<DMatrix<f64>>,
    log_dets: Vec<f64>,
}

/// EM settings.
#[derive(Debug, Clone, Copy)]
pub struct EmConfig {
    /// Maximum EM iterations.
    pub max_iterations: usize,
    /// Stop when the mean log-likelihood per point improves by less than this.
    pub tol: f64,
    /// Added to every covariance's diagonal.
    pub reg: f64,
    /// Seed of the initial assignment.
    pub seed: u64,
}

impl Gmm {
    /// Fits `k` clusters to the columns of `points` (d×n).
    pub fn fit(points: &DMatrix<f64>, k: usize, cfg: EmConfig) -> Self {
        let (d, n) = points.shape();
        let k = k.clamp(1, n.max(1));
        let mut rng = rng_from_seed(cfg.seed);
        // Responsibilities k×n from a random hard assignment.
        let mut resp = DMatrix::zeros(k, n);
        for j in 0..n {
            resp[(rng.random_range(0..k), j)] = 1.0;
        }
        let mut gmm = Self {
            weights: vec![1.0 / k as f64; k],
            means: vec![DVector::zeros(d); k],
            covs: vec![DMatrix::identity(d, d); k],
            inv_chols: vec![DMatrix::identity(d, d); k],
            log_dets: vec![0.0; k],
        };
        let mut prev = f64::NEG_INFINITY;
        for _ in 0..cfg.max_iterations {
            gmm.m_step(points, &resp, cfg.reg);
            let (r, ll) = gmm.e_step(points);
            resp = r;
            if ll - prev < cfg.tol {
                break;
            }
            prev = ll;
        }
        gmm
    }

    /// Number of clusters.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// Whether the mixture is empty.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// log N(x | μ_k, Σ_k) for every cluster and point, k×n.
    ///
    /// ‖L_k⁻¹(x − μ_k)‖² for all k at once: the stacked factors [L_1⁻¹; …; L_K⁻¹] (Kd×d)
    /// times the points (d×n) is one large matrix product, split over column blocks for the
    /// thread pool; then L_k⁻¹μ_k is subtracted.
    fn log_densities(&self, points: &DMatrix<f64>) -> DMatrix<f64> {
        let (d, n) = points.shape();
        let kk = self.len();
        let c = -0.5 * d as f64 * (2.0 * std::f64::consts::PI).ln();
        let mut stacked = DMatrix::zeros(kk * d, d);
        let mut shift = DVector::zeros(kk * d);
        for k in 0..kk {
            stacked
                .view_mut((k * d, 0), (d, d))
                .copy_from(&self.inv_chols[k]);
            shift
                .rows_mut(k * d, d)
                .copy_from(&(&self.inv_chols[k] * &self.means[k]));
        }
        let block = n.div_ceil(rayon::current_num_threads().max(1)).max(64);
        let starts: Vec<usize> = (0..n).step_by(block).collect();
        let parts: Vec<DMatrix<f64>> = starts
            .par_iter()
            .map(|&j0| {
                let m = block.min(n - j0);
                let y = &stacked * points.columns(j0, m);
                DMatrix::from_fn(kk, m, |k, j| {
                    let col = y.column(j);
                    let mut s2 = 0.0;
                    for i in 0..d {
                        let v = col[k * d + i] - shift[k * d + i];
                        s2 += v * v;
                    }
                    c - 0.5 * self.log_dets[k] - 0.5 * s2
                })
            })
            .collect();
        let mut out = DMatrix::zeros(kk, n);
        for (&j0, p) in starts.iter().zip(parts) {
            out.columns_mut(j0, p.ncols()).copy_from(&p);
        }
        out
    }

    /// Posterior responsibilities (k×n) and the mean log-likelihood per point.
    fn e_step(&self, points: &DMatrix<f64>) -> (DMatrix<f64>, f64) {
        let mut lp = self.log_densities(points);
        let mut total = 0.0;
        for j in 0..lp.ncols() {
            let mut col = lp.column_mut(j);
            for k in 0..col.len() {
                col[k] += self.weights[k].max(1e-300).ln();
            }
            let m = col.max();
            let lse = m + col.iter().map(|v| (v - m).exp()).sum::<f64>().ln();
            total += lse;
            for v in col.iter_mut() {
                *v = (*v - lse).exp();
            }
        }
        (lp, total / points.ncols().max(1) as f64)
    }

    fn m_step(&mut self, points: &DMatrix<f64>, resp: &DMatrix<f64>, reg: f64) {
        let (d, n) = points.shape();
        // Clusters are independent: fit them in parallel. Points whose responsibility is
        // below 1e-12 of the cluster's largest are skipped (their share of the moments is
        // below 1e-12 relative); after a few iterations most points leave most clusters.
        let fitted: Vec<(f64, DVector<f64>, DMatrix<f64>)> = (0..self.len())
            .into_par_iter()
            .map(|k| {
                let row = resp.row(k);
                let top = row.max();
                let mut idx: Vec<usize> = (0..n).filter(|&j| row[j] > 1e-12 * top).collect();
                let mut r: Vec<f64> = idx.iter().map(|&j| row[j]).collect();
                let mut mass: f64 = r.iter().sum();
                if mass < 1e-8 {
                    // Re-seed an empty cluster on one point with a unit share.
                    idx = vec![k % n];
                    r = vec![1.0];
                    mass = 1.0;
                }
                let sub = points.select_columns(&idx);
                let w = DVector::from_vec(r);
                let mean = &sub * &w / mass;
                let mut centred = sub;
                for (j, mut col) in centred.column_iter_mut().enumerate() {
                    col -= &mean;
                    col *= (w[j] / mass).sqrt();
                }
                let cov =
                    symmetrize(&(&centred * centred.transpose())) + DMatrix::identity(d, d) * reg;
                (mass / n as f64, mean, cov)
            })
            .collect();
        for (k, (weight, mean, cov)) in fitted.into_iter().enumerate() {
            let (chol, _) = cholesky_jitter(&cov);
            self.log_dets[k] = log_det(&chol);
            self.inv_chols[k] = chol
                .l()
                .solve_lower_triangular(&DMatrix::identity(d, d))
                .unwrap_or_else(|| DMatrix::identity(d, d));
            self.weights[k] = weight;
            self.means[k] = mean;
            self.covs[k] = cov;
        }
        let total: f64 = self.weights.iter().sum();
        for w in &mut self.weights {
            *w /= total;
        }
    }

    /// Posterior responsibilities of the columns of `points`, k×n.
    pub fn responsibilities(&self, points: &DMatrix<f64>) -> DMatrix<f64> {
        self.e_step(points).0
    }

    /// Mean and covariance of the mixture re-weighted by `w`.
    pub fn moments(&self, w: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let d = self.means[0].len();
        let mut mu = DVector::zeros(d);
        for (wk, m) in w.iter().zip(&self.means) {
            mu += m * *wk;
        }
        let mut phi = DMatrix::zeros(d, d);
        for ((wk, m), c) in w.iter().zip(&self.means).zip(&self.covs) {
            let dm = m - &mu;
            phi += (c + &dm * dm.transpose()) * *wk;
        }
        (mu, symmetrize(&phi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::seed::standard_normal;

    #[test]
    fn separates_two_clusters() {
        let mut rng = rng_from_seed(1);
        let n = 400;
        let pts = DMatrix::from_fn(2, n, |i, j| {
            let centre = if j < n / 2 { -3.0 } else { 3.0 };
            (if i == 0 { centre } else { 0.0 }) + 0.3 * standard_normal(&mut rng)
        });
        let cfg = EmConfig {
            max_iterations: 100,
            tol: 1e-8,
            reg: 1e-6,
            seed: 2,
        };
        let g = Gmm::fit(&pts, 2, cfg);
        let mut xs: Vec<f64> = g.means.iter().map(|m| m[0]).collect();
        xs.sort_by(f64::total_cmp);
        assert!(
            (xs[0] + 3.0).abs() < 0.1 && (xs[1] - 3.0).abs() < 0.1,
            "{xs:?}"
        );
        assert!(g.weights.iter().all(|w| (w - 0.5).abs() < 0.05));
        let resp = g.responsibilities(&pts.columns(0, 10).into_owned());
        let w: Vec<f64> = (0..g.len()).map(|k| resp.row(k).sum() / 10.0).collect();
        assert!(w.iter().any(|v| *v > 0.99), "{w:?}");
        let (mu, phi) = g.moments(&w);
        assert!((mu[0] + 3.0).abs() < 0.2 && phi[(0, 0)] < 0.5);
    }
}
