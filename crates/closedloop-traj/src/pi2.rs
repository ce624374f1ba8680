//! PI2 with a KL bound per time step (thesis Sec. 2.3.2, 2.4.1, 3.3.2, Eq. 3.2–3.4, A.1.2).
//!
//! For each step t the sampled feed-forward controls k_{i,t} = u_{i,t} − K_t x_{i,t} are
//! re-weighted by P_{i,t} ∝ exp(−S_{i,t}/η_t), S the cost-to-go, and the new k_t and C_t are
//! their weighted mean and covariance (Stulp & Sigaud 2012). The temperature η_t minimises
//! the dual g(η) = ηε + η log (1/N) Σ_i exp(−S_{i,t}/η) (Eq. 3.4); its stationarity condition
//! is KL(P_t ‖ uniform) = ε, which is solved by bisection on log η — monotone, so it always
//! converges — with η ≥ `min_temperature`. Feedback gains are kept fixed (initialised from
//! a demonstration or an LQR solution, or zero).
//!
//! Optionally (the reference implementation's default) the covariance is damped: only its
//! scale tr(C_old⁻¹ C_w)/du, raised to 1/damping, is taken from the weighted samples, which
//! keeps exploration from collapsing with few samples. Every covariance is floored at
//! `min_variance`.

use crate::Tvlg;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// How PI2 sets the new covariance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CovarianceUpdate {
    /// The weighted sample covariance (the thesis' formula).
    Weighted,
    /// C_old scaled by (tr(C_old⁻¹ C_w)/du)^(1/damping).
    Damped(f64),
}

/// PI2 settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pi2Config {
    /// KL bound ε per step, in nats.
    pub kl_step: f64,
    /// Smallest temperature.
    pub min_temperature: f64,
    /// Covariance rule.
    pub covariance: CovarianceUpdate,
    /// Floor of covariance eigenvalues.
    pub min_variance: f64,
}

impl Default for Pi2Config {
    fn default() -> Self {
        Self {
            kl_step: 1.0,
            min_temperature: 1e-3,
            covariance: CovarianceUpdate::Damped(2.0),
            min_variance: 1e-8,
        }
    }
}

/// KL(P ‖ uniform) of the soft-max weights of `costs` at temperature `eta`, and the weights.
pub fn softmax_weights(costs: &[f64], eta: f64) -> (Vec<f64>, f64) {
    let n = costs.len() as f64;
    let min = costs.iter().copied().fold(f64::INFINITY, f64::min);
    let mut w: Vec<f64> = costs.iter().map(|c| (-(c - min) / eta).exp()).collect();
    let z: f64 = w.iter().sum();
    for v in &mut w {
        *v /= z;
    }
    let kl = w
        .iter()
        .filter(|v| **v > 0.0)
        .map(|v| v * (n * v).ln())
        .sum::<f64>();
    (w, kl.max(0.0))
}

/// The dual g(η) of Eq. 3.4 (shifted by the minimum cost for stability).
pub fn dual(costs: &[f64], eta: f64, eps: f64) -> f64 {
    let n = costs.len() as f64;
    let min = costs.iter().copied().fold(f64::INFINITY, f64::min);
    let s: f64 = costs.iter().map(|c| (-(c - min) / eta).exp()).sum();
    eta * eps - min + eta * (s / n).ln()
}

/// KL(P ‖ uniform) at temperature `eta` without forming P:
/// KL = ln N − ln Z − Σ e_i d_i / (Z η), with d_i = c_i − min c, e_i = exp(−d_i/η), Z = Σ e_i.
fn kl_at(costs: &[f64], min: f64, eta: f64) -> f64 {
    let (mut z, mut ed) = (0.0, 0.0);
    for c in costs {
        let d = c - min;
        let e = (-d / eta).exp();
        z += e;
        ed += e * d;
    }
    ((costs.len() as f64).ln() - z.ln() - ed / (z * eta)).max(0.0)
}

/// The temperature minimising [`dual`] over η ≥ `min_eta`: the root of KL(η) = ε, found by
/// bisection in log η to within 0.1% of ε (well inside the ±10% the bound allows).
pub fn temperature(costs: &[f64], eps: f64, min_eta: f64) -> f64 {
    let min = costs.iter().copied().fold(f64::INFINITY, f64::min);
    if kl_at(costs, min, min_eta) <= eps {
        return min_eta; // even the coldest weights stay within the bound
    }
    // KL decreases monotonically in η: bracket, then bisect in log η.
    let spread = costs.iter().copied().fold(f64::NEG_INFINITY, f64::max) - min;
    let mut hi = spread.max(min_eta);
    while kl_at(costs, min, hi) > eps {
        hi *= 10.0;
    }
    let mut lo = min_eta;
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        let kl = kl_at(costs, min, mid);
        if (kl - eps).abs() <= 1e-3 * eps {
            return mid;
        }
        if kl > eps {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo < 1.0 + 1e-12 {
            break;
        }
    }
    hi
}

/// Outcome of a PI2 update.
#[derive(Debug, Clone)]
pub struct Pi2Result {
    /// The new controller (K from the old one).
    pub controller: Tvlg,
    /// η_t used.
    pub eta: Vec<f64>,
    /// P_{i,t}, [T][N].
    pub weights: Vec<Vec<f64>>,
}

/// The PI2 update of `old` from feed-forward samples `ffw` [N][T] and costs-to-go `s`
/// [N][≥T]. Temperatures come from `eta` when given, else from the dual per step.
pub fn pi2_update(
    old: &Tvlg,
    ffw: &[Vec<DVector<f64>>],
    s: &[Vec<f64>],
    eta: Option<&[f64]>,
    cfg: &Pi2Config,
) -> Pi2Result {
    let (t_max, du) = (old.horizon(), old.du());
    let n = ffw.len();
    let mut offsets = Vec::with_capacity(t_max);
    let mut covs = Vec::with_capacity(t_max);
    let mut etas = Vec::with_capacity(t_max);
    let mut weights = Vec::with_capacity(t_max);
    for t in 0..t_max {
        let costs: Vec<f64> = s.iter().map(|row| row[t]).collect();
        let e = eta.map_or_else(
            || temperature(&costs, cfg.kl_step, cfg.min_temperature),
            |e| e[t],
        );
        let (w, _) = softmax_weights(&costs, e.max(1e-300));
        let mut mean = DVector::zeros(du);
        for i in 0..n {
            mean += &ffw[i][t] * w[i];
        }
        let mut cov = DMatrix::zeros(du, du);
        for i in 0..n {
            let d = &ffw[i][t] - &mean;
            cov += &d * d.transpose() * w[i];
        }
        let cov = match cfg.covariance {
            CovarianceUpdate::Weighted => cov,
            CovarianceUpdate::Damped(damping) => {
                let mult = (old.inv_cov(t) * &cov).trace() / du as f64;
                old.cov(t) * mult.max(1e-12).powf(1.0 / damping)
            }
        };
        offsets.push(mean);
        covs.push(cov);
        etas.push(e);
        weights.push(w);
    }
    Pi2Result {
        controller: Tvlg::new(old.gains.clone(), offsets, covs, cfg.min_variance),
        eta: etas,
        weights,
    }
}

/// Feed-forward samples u_{i,t} − K_t x_{i,t} under `c`'s gains.
pub fn feedforward(
    c: &Tvlg,
    x: &[Vec<DVector<f64>>],
    u: &[Vec<DVector<f64>>],
) -> Vec<Vec<DVector<f64>>> {
    x.iter()
        .zip(u)
        .map(|(xs, us)| {
            (0..c.horizon())
                .map(|t| &us[t] - &c.gains[t] * &xs[t])
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn weights_sum_to_one_and_meet_the_bound(
            costs in proptest::collection::vec(-100.0f64..100.0, 2..40),
            eps in 0.01f64..2.0,
        ) {
            let eta = temperature(&costs, eps, 1e-6);
            let (w, kl) = softmax_weights(&costs, eta);
            prop_assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9);
            prop_assert!(w.iter().all(|v| v.is_finite() && *v >= 0.0));
            // Either the bound is met within 10%, or it cannot be reached (coldest weights).
            prop_assert!(kl <= eps * 1.1 + 1e-12);
            prop_assert!(eta <= 1e-6 * (1.0 + 1e-9) || (kl - eps).abs() <= 0.1 * eps);
        }

        #[test]
        fn temperature_minimises_the_dual(costs in proptest::collection::vec(0.0f64..10.0, 5..20)) {
            let eta = temperature(&costs, 0.5, 1e-6);
            let g = dual(&costs, eta, 0.5);
            prop_assert!(g <= dual(&costs, eta * 1.05, 0.5) + 1e-9);
            prop_assert!(eta <= 1e-6 * 1.0001 || g <= dual(&costs, eta / 1.05, 0.5) + 1e-9);
        }
    }

    #[test]
    fn update_moves_towards_low_cost_samples() {
        let old = Tvlg::constant(1, 1, &[0.0], 1.0);
        let ffw = vec![
            vec![DVector::from_element(1, -1.0)],
            vec![DVector::from_element(1, 1.0)],
        ];
        let s = vec![vec![0.0], vec![10.0]];
        let r = pi2_update(&old, &ffw, &s, None, &Pi2Config::default());
        assert!(r.controller.offsets[0][0] < -0.2);
        assert!(r.weights[0][0] > r.weights[0][1]);
    }
}
