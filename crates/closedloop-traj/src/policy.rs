//! The global policy seen by MDGPS (thesis Sec. 2.3.1, 3.5): anything with a mean action
//! π(x), a Gaussian exploration covariance and a supervised fitting step. The Burn MLP
//! Gaussian policy implements it in the networks crate; [`LinearPolicy`] (weighted ridge
//! least squares) is the dependency-free one used in tests and linear baselines.
//!
//! [`linearize`] turns π into a TVLG controller along a state trajectory (central finite
//! differences of π at each step's mean state) — the form MDGPS' KL constraint needs.

use crate::Tvlg;
use crate::spd::cholesky_jitter;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// A global policy π(u|x) = N(mean(x), Σ_π).
pub trait GlobalPolicy: Send + Sync {
    /// State dimension.
    fn dx(&self) -> usize;
    /// Action dimension.
    fn du(&self) -> usize;
    /// Mean action at `x`.
    fn mean(&self, x: &[f64]) -> Vec<f64>;
    /// Exploration covariance Σ_π.
    fn covariance(&self) -> &DMatrix<f64>;
    /// Sets Σ_π.
    fn set_covariance(&mut self, cov: DMatrix<f64>);
    /// Supervised step: regress mean(x_i) onto `targets[i]` with sample weights; returns
    /// the final weighted mean squared error.
    fn fit(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        weights: &[f64],
        seed: u64,
    ) -> f64;
    /// Supervised step under per-sample precision matrices P_i (du × du): minimise
    /// Σ_i (π(x_i) − y_i)ᵀ P_i (π(x_i) − y_i), the reference implementation's MDGPS loss
    /// (`policy_opt.update(obs, tgt_mu, tgt_prc, tgt_wt)`), which weights each target by how
    /// sure its local controller is (Q_uu). The default folds P_i into the scalar weight
    /// tr(P_i)/du — exact for isotropic precisions; the MLP overrides it with the full form.
    fn fit_precision(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        precisions: &[DMatrix<f64>],
        seed: u64,
    ) -> f64 {
        let w: Vec<f64> = precisions
            .iter()
            .map(|p| p.trace() / p.nrows().max(1) as f64)
            .collect();
        self.fit(x, targets, &w, seed)
    }
}

/// π linearised along `states` (one per step): K_t = ∂π/∂x, k_t = π(x̄_t) − K_t x̄_t, C_t = Σ_π.
pub fn linearize(pi: &dyn GlobalPolicy, states: &[DVector<f64>]) -> Tvlg {
    let (dx, du) = (pi.dx(), pi.du());
    let mut gains = Vec::with_capacity(states.len());
    let mut offsets = Vec::with_capacity(states.len());
    for x in states {
        let mut k = DMatrix::zeros(du, dx);
        for j in 0..dx {
            let h = 1e-5 * (1.0 + x[j].abs());
            let mut xp = x.clone();
            xp[j] += h;
            let mut xm = x.clone();
            xm[j] -= h;
            let (p, m) = (pi.mean(xp.as_slice()), pi.mean(xm.as_slice()));
            for i in 0..du {
                k[(i, j)] = (p[i] - m[i]) / (2.0 * h);
            }
        }
        let u0 = DVector::from_vec(pi.mean(x.as_slice()));
        offsets.push(&u0 - &k * x);
        gains.push(k);
    }
    let n = states.len();
    Tvlg::new(gains, offsets, vec![pi.covariance().clone(); n], 0.0)
}

/// π as a sampling policy: mean(x) + L_π ε.
pub struct NoisyGlobal<'a> {
    pi: &'a dyn GlobalPolicy,
    chol: DMatrix<f64>,
}

impl<'a> NoisyGlobal<'a> {
    /// Wraps `pi`.
    pub fn new(pi: &'a dyn GlobalPolicy) -> Self {
        Self {
            pi,
            chol: cholesky_jitter(pi.covariance()).0.l(),
        }
    }
}

impl crate::samples::NoisyPolicy for NoisyGlobal<'_> {
    fn du(&self) -> usize {
        self.pi.du()
    }
    fn act(&self, _t: usize, x: &[f64], eps: &[f64]) -> Vec<f64> {
        let m = DVector::from_vec(self.pi.mean(x));
        (m + &self.chol * DVector::from_column_slice(eps))
            .as_slice()
            .to_vec()
    }
}

/// π(x) = W x + b with covariance Σ_π, fitted by weighted ridge least squares.
///
/// With `memory` m > 0 the fit is recursive: the normal equations of earlier fits are kept,
/// scaled by m per fit, and added to the new data's — what warm-started, incremental
/// training gives a network. With global policy sampling every iteration brings only a few
/// new instances, and a from-scratch fit on them forgets everything else.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearPolicy {
    /// W, du×dx.
    pub weight: DMatrix<f64>,
    /// b, du.
    pub bias: DVector<f64>,
    /// Σ_π.
    pub cov: DMatrix<f64>,
    /// Ridge penalty on W.
    pub ridge: f64,
    /// Forgetting factor of earlier fits' normal equations, in [0, 1); 0 fits afresh.
    #[serde(default)]
    pub memory: f64,
    /// Accumulated normal equations (A, B) of earlier fits.
    #[serde(default)]
    normal: Option<(DMatrix<f64>, DMatrix<f64>)>,
}

impl LinearPolicy {
    /// W = 0, b = 0, Σ_π = variance·I.
    pub fn new(dx: usize, du: usize, variance: f64) -> Self {
        Self {
            weight: DMatrix::zeros(du, dx),
            bias: DVector::zeros(du),
            cov: DMatrix::identity(du, du) * variance,
            ridge: 1e-6,
            memory: 0.0,
            normal: None,
        }
    }
}

impl GlobalPolicy for LinearPolicy {
    fn dx(&self) -> usize {
        self.weight.ncols()
    }
    fn du(&self) -> usize {
        self.weight.nrows()
    }
    fn mean(&self, x: &[f64]) -> Vec<f64> {
        (&self.weight * DVector::from_column_slice(x) + &self.bias)
            .as_slice()
            .to_vec()
    }
    fn covariance(&self) -> &DMatrix<f64> {
        &self.cov
    }
    fn set_covariance(&mut self, cov: DMatrix<f64>) {
        self.cov = cov;
    }
    fn fit(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        weights: &[f64],
        _seed: u64,
    ) -> f64 {
        let (dx, du) = (self.dx(), self.du());
        // Normal equations over [x; 1]: (Σ w φφᵀ + λI) Θᵀ = Σ w φ yᵀ.
        let mut a = DMatrix::zeros(dx + 1, dx + 1);
        let mut b = DMatrix::zeros(dx + 1, du);
        for ((xi, yi), wi) in x.iter().zip(targets).zip(weights) {
            let mut phi = DVector::from_element(dx + 1, 1.0);
            phi.rows_mut(0, dx).copy_from(xi);
            a += &phi * phi.transpose() * *wi;
            b += &phi * yi.transpose() * *wi;
        }
        if self.memory > 0.0 {
            if let Some((a0, b0)) = &self.normal {
                a += a0 * self.memory;
                b += b0 * self.memory;
            }
            self.normal = Some((a.clone(), b.clone()));
        }
        for i in 0..dx {
            a[(i, i)] += self.ridge;
        }
        let theta = cholesky_jitter(&a).0.solve(&b).transpose();
        self.weight = theta.columns(0, dx).into_owned();
        self.bias = theta.column(dx).into_owned();
        let wsum: f64 = weights.iter().sum::<f64>().max(1e-300);
        x.iter()
            .zip(targets)
            .zip(weights)
            .map(|((xi, yi), wi)| {
                wi * (DVector::from_vec(self.mean(xi.as_slice())) - yi).norm_squared()
            })
            .sum::<f64>()
            / wsum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_keeps_earlier_data_in_the_fit() {
        let xs = |o: f64| -> Vec<DVector<f64>> {
            (0..5)
                .map(|i| DVector::from_element(1, o + i as f64))
                .collect()
        };
        let ys =
            |v: &[DVector<f64>], k: f64| -> Vec<DVector<f64>> { v.iter().map(|x| x * k).collect() };
        let mut fresh = LinearPolicy::new(1, 1, 1.0);
        let mut rec = LinearPolicy {
            memory: 1.0,
            ..LinearPolicy::new(1, 1, 1.0)
        };
        for p in [&mut fresh, &mut rec] {
            let a = xs(0.0);
            p.fit(&a, &ys(&a, 1.0), &[1.0; 5], 0);
            let b = xs(10.0);
            p.fit(&b, &ys(&b, 3.0), &[1.0; 5], 0);
        }
        // Afresh: the second data set's line exactly; with memory a compromise that still
        // explains the first data set better.
        assert!((fresh.weight[(0, 0)] - 3.0).abs() < 1e-6);
        let first = xs(0.0);
        let err = |p: &LinearPolicy| -> f64 {
            first
                .iter()
                .map(|x| (p.mean(x.as_slice())[0] - x[0]).powi(2))
                .sum()
        };
        assert!(
            err(&rec) < 0.5 * err(&fresh),
            "{} vs {}",
            err(&rec),
            err(&fresh)
        );
    }

    #[test]
    fn linear_fit_and_linearisation_are_exact_for_linear_targets() {
        let mut p = LinearPolicy::new(2, 1, 0.1);
        let xs: Vec<DVector<f64>> = (0..20)
            .map(|i| DVector::from_column_slice(&[i as f64 * 0.1, (i * i) as f64 * 0.01]))
            .collect();
        let ys: Vec<DVector<f64>> = xs
            .iter()
            .map(|x| DVector::from_element(1, 2.0 * x[0] - x[1] + 0.5))
            .collect();
        let mse = p.fit(&xs, &ys, &[1.0; 20], 0);
        assert!(mse < 1e-8, "{mse}");
        let lin = linearize(&p, &xs[..3]);
        assert!(
            (lin.gains[1][(0, 0)] - 2.0).abs() < 1e-5 && (lin.gains[1][(0, 1)] + 1.0).abs() < 1e-5
        );
        assert!((lin.offsets[2][0] - 0.5).abs() < 1e-5);
    }
}
