//! The GMM dynamics prior: a buffer of recent transitions [x_t; u_t; x_{t+1}], a mixture
//! fitted on it, and per-step normal-inverse-Wishart parameters from the mixture's moments
//! under that step's responsibilities. The trainer keeps one per condition (the reference
//! implementation's layout: each condition's dynamics object owns its prior) unless
//! [`PriorConfig::shared`] pools all conditions into one.

use super::gmm::{EmConfig, Gmm};
use crate::Samples;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Prior settings (defaults follow the reference implementation's scale).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PriorConfig {
    /// Most clusters.
    pub max_clusters: usize,
    /// Fewest transitions per cluster (K = n / this, at least 1).
    pub min_points_per_cluster: usize,
    /// Rollouts kept in the buffer (oldest dropped first).
    pub max_rollouts: usize,
    /// Pseudo-count of the prior, in rollouts' worth of evidence per step.
    pub strength: f64,
    /// EM iterations.
    pub em_iterations: usize,
    /// EM stops when the mean log-likelihood per point gains less than this.
    pub em_tol: f64,
    /// One prior over all conditions' rollouts instead of one per condition.
    #[serde(default)]
    pub shared: bool,
}

impl Default for PriorConfig {
    fn default() -> Self {
        Self {
            max_clusters: 20,
            min_points_per_cluster: 40,
            max_rollouts: 20,
            strength: 1.0,
            em_iterations: 100,
            em_tol: 1e-5,
            shared: false,
        }
    }
}

/// A fitted prior and its transition buffer.
#[derive(Debug, Clone)]
pub struct DynamicsPrior {
    cfg: PriorConfig,
    buffer: VecDeque<DMatrix<f64>>,
    gmm: Option<Gmm>,
}

impl DynamicsPrior {
    /// An empty prior.
    pub fn new(cfg: PriorConfig) -> Self {
        Self {
            cfg,
            buffer: VecDeque::new(),
            gmm: None,
        }
    }

    /// Adds rollouts to the buffer and refits the mixture (seeded by `seed`).
    pub fn update(&mut self, samples: &[&Samples], seed: u64) {
        for s in samples {
            for i in 0..s.len() {
                self.buffer.push_back(transitions(s, i));
            }
        }
        while self.buffer.len() > self.cfg.max_rollouts.max(1) {
            self.buffer.pop_front();
        }
        let cols: usize = self.buffer.iter().map(|m| m.ncols()).sum();
        if cols == 0 {
            return;
        }
        let d = self.buffer[0].nrows();
        let mut pts = DMatrix::zeros(d, cols);
        let mut j = 0;
        for m in &self.buffer {
            pts.columns_mut(j, m.ncols()).copy_from(m);
            j += m.ncols();
        }
        let k =
            (cols / self.cfg.min_points_per_cluster.max(1)).clamp(1, self.cfg.max_clusters.max(1));
        let em = EmConfig {
            max_iterations: self.cfg.em_iterations,
            tol: self.cfg.em_tol,
            reg: 1e-6,
            seed,
        };
        self.gmm = Some(Gmm::fit(&pts, k, em));
    }

    /// The NIW prior (μ₀, Φ, κ) of every step of `s`: the mixture's moments under the mean
    /// responsibilities of that step's transitions (one E-step over all of them); `None`
    /// before any fit.
    pub fn eval_steps(&self, s: &Samples) -> Option<Vec<(DVector<f64>, DMatrix<f64>, f64)>> {
        let gmm = self.gmm.as_ref()?;
        let (n, t_max) = (s.len(), s.horizon());
        let per: Vec<DMatrix<f64>> = (0..n).map(|i| transitions(s, i)).collect();
        let d = per.first()?.nrows();
        // Column i·T + t is rollout i's transition at step t.
        let mut pts = DMatrix::zeros(d, n * t_max);
        for (i, m) in per.iter().enumerate() {
            pts.columns_mut(i * t_max, t_max).copy_from(m);
        }
        let resp = gmm.responsibilities(&pts);
        Some(
            (0..t_max)
                .map(|t| {
                    let w: Vec<f64> = (0..gmm.len())
                        .map(|k| (0..n).map(|i| resp[(k, i * t_max + t)]).sum::<f64>() / n as f64)
                        .collect();
                    let (mu, phi) = gmm.moments(&w);
                    (mu, phi, self.cfg.strength)
                })
                .collect(),
        )
    }

    /// Number of clusters of the current fit.
    pub fn clusters(&self) -> usize {
        self.gmm.as_ref().map_or(0, Gmm::len)
    }
}

/// Rollout i's transitions as columns [x_t; u_t; x_{t+1}], (2dx+du)×T.
pub(crate) fn transitions(s: &Samples, i: usize) -> DMatrix<f64> {
    let (dx, du, t) = (s.dx(), s.du(), s.horizon());
    let mut m = DMatrix::zeros(2 * dx + du, t);
    for step in 0..t {
        let mut col = m.column_mut(step);
        col.rows_mut(0, dx).copy_from(&s.x[i][step]);
        col.rows_mut(dx, du).copy_from(&s.u[i][step]);
        col.rows_mut(dx + du, dx).copy_from(&s.x[i][step + 1]);
    }
    m
}
