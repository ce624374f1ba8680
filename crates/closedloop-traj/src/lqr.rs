//! LQR-FLM (thesis Sec. 3.3.1, Appendix A.1.1): a KL-constrained LQR backward pass over
//! fitted linear dynamics and a quadratic cost, with a *separate* KL bound ε_t per step.
//!
//! For dual variables η_t the per-step Lagrangian's minimiser is
//! C_t = (Q_uu/η_t + Ĉ_t⁻¹)⁻¹, K_t = −C_t(Q_ux/η_t − Ĉ_t⁻¹K̂_t), k_t = −C_t(Q_u/η_t − Ĉ_t⁻¹k̂_t),
//! where (K̂, k̂, Ĉ) is the reference controller (the previous local policy, or the global
//! policy's linearisation under MDGPS). The value function then uses the general update
//! for non-optimal gains (Tassa et al. 2012; A.1.1). When Q_uu/η_t + Ĉ_t⁻¹ is not positive
//! definite, η_t grows (×10) until it is — as η_t → ∞ the matrix tends to Ĉ_t⁻¹, which is
//! PD by construction, so the loop ends without panicking or producing NaN.
//!
//! [`lqr_flm`] searches the η_t in log space (a per-step secant on log KL_t against
//! log η_t, at most a decade per pass) until every step's KL, measured under the *new*
//! controller's state distribution (the thesis' footnote to Eq. 3.6), is within
//! ±`tolerance` of ε_t, or ε_t is not reached even at the smallest η (the constraint is
//! inactive). A step the backward pass forces to
//! the largest η (an unusable model) keeps the reference for the rest of the search, and a
//! KL that cannot be measured (a non-finite state distribution downstream) counts as
//! unbounded, so those steps keep the reference too and the result says it did not converge.

use crate::Tvlg;
use crate::cost::QuadraticCost;
use crate::dynamics::LinearDynamics;
use crate::forward::{forward, kl_per_step};
use crate::spd::{cholesky, symmetrize};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::f64::consts::LN_10;

/// Dual-search settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LqrConfig {
    /// Smallest η.
    pub min_eta: f64,
    /// Largest η.
    pub max_eta: f64,
    /// Most backward passes of the search.
    pub max_iterations: usize,
    /// Accepted relative KL error, |KL_t − ε_t| ≤ tolerance·ε_t.
    pub tolerance: f64,
    /// Floor of the new controller's covariance eigenvalues.
    pub min_variance: f64,
}

impl Default for LqrConfig {
    fn default() -> Self {
        Self {
            min_eta: 1e-8,
            max_eta: 1e16,
            max_iterations: 100,
            tolerance: 0.1,
            min_variance: 1e-8,
        }
    }
}

/// Outcome of an LQR-FLM update.
#[derive(Debug, Clone)]
pub struct LqrResult {
    /// The new controller.
    pub controller: Tvlg,
    /// Final η_t.
    pub eta: Vec<f64>,
    /// KL_t of the new controller against the reference.
    pub kl: Vec<f64>,
    /// Backward passes used.
    pub iterations: usize,
    /// Whether every step met its bound within tolerance (or was inactive).
    pub converged: bool,
}

/// One backward pass for fixed η (raised in place where Q_uu/η + Ĉ⁻¹ is not PD).
pub fn backward(
    reference: &Tvlg,
    dynamics: &LinearDynamics,
    cost: &QuadraticCost,
    eta: &mut [f64],
    cfg: &LqrConfig,
) -> Tvlg {
    let (t_max, dx, du) = (reference.horizon(), reference.dx(), reference.du());
    let mut gains = vec![DMatrix::zeros(du, dx); t_max];
    let mut offsets = vec![DVector::zeros(du); t_max];
    let mut covs = vec![DMatrix::zeros(du, du); t_max];
    let mut vxx = cost.cm[t_max].view((0, 0), (dx, dx)).into_owned();
    let mut vx = cost.cv[t_max].rows(0, dx).into_owned();
    for t in (0..t_max).rev() {
        let f = &dynamics.fm[t];
        let ft = f.transpose();
        let qtt = symmetrize(&(&cost.cm[t] + &ft * &vxx * f));
        let qt = &cost.cv[t] + &ft * (&vx + &vxx * &dynamics.fv[t]);
        if qtt.iter().chain(qt.iter()).any(|v| !v.is_finite()) {
            // Unusable model here: keep the reference and forget the future.
            gains[t] = reference.gains[t].clone();
            offsets[t] = reference.offsets[t].clone();
            covs[t] = reference.cov(t).clone();
            vxx = cost.cm[t].view((0, 0), (dx, dx)).into_owned();
            vx = cost.cv[t].rows(0, dx).into_owned();
            eta[t] = cfg.max_eta;
            continue;
        }
        let quu = qtt.view((dx, dx), (du, du)).into_owned();
        let qux = qtt.view((dx, 0), (du, dx)).into_owned();
        let qu = qt.rows(dx, du).into_owned();
        let ci = reference.inv_cov(t);
        let chol = loop {
            let inv_term = &quu / eta[t] + ci;
            match cholesky(&inv_term) {
                Some(c) => break c,
                None if eta[t] < cfg.max_eta => eta[t] = (eta[t] * 10.0).min(cfg.max_eta),
                None => break cholesky(ci).unwrap_or_else(|| crate::spd::cholesky_jitter(ci).0),
            }
        };
        let cov = chol.inverse();
        let k_term = &qu / eta[t] - ci * &reference.offsets[t];
        let kk_term = &qux / eta[t] - ci * &reference.gains[t];
        let k = -chol.solve(&k_term);
        let kk = -chol.solve(&kk_term);
        let qxu = qux.transpose();
        vxx = symmetrize(
            &(qtt.view((0, 0), (dx, dx))
                + kk.transpose() * &quu * &kk
                + &qxu * &kk
                + kk.transpose() * &qux),
        );
        vx = qt.rows(0, dx) + kk.transpose() * &qu + kk.transpose() * &quu * &k + &qxu * &k;
        gains[t] = kk;
        offsets[t] = k;
        covs[t] = cov;
    }
    Tvlg::new(gains, offsets, covs, cfg.min_variance)
}

/// LQR-FLM: the controller minimising the approximate cost subject to KL_t ≤ ε_t against
/// `reference`, starting the dual search from `eta0`.
pub fn lqr_flm(
    reference: &Tvlg,
    dynamics: &LinearDynamics,
    cost: &QuadraticCost,
    kl_step: &[f64],
    eta0: &[f64],
    cfg: &LqrConfig,
) -> LqrResult {
    let t_max = reference.horizon();
    let mut eta: Vec<f64> = eta0
        .iter()
        .map(|e| e.clamp(cfg.min_eta, cfg.max_eta))
        .collect();
    let mut best: Option<Iterate> = None;
    let mut iterations = 0;
    let mut prev: Vec<Option<(f64, f64)>> = vec![None; t_max];
    // Steps the backward pass forced to the largest η (an unusable model, or no PD
    // Q_uu/η + Ĉ⁻¹ below it) keep the reference for the rest of the search.
    let mut pinned = vec![false; t_max];
    for _ in 0..cfg.max_iterations {
        iterations += 1;
        let mut e = eta.clone();
        let c = backward(reference, dynamics, cost, &mut e, cfg);
        for ((p, forced), asked) in pinned.iter_mut().zip(&e).zip(&eta) {
            *p |= *forced >= cfg.max_eta && *asked < cfg.max_eta;
        }
        let m = forward(&c, dynamics);
        let kl = kl_per_step(&c, reference, &m.x_mean, &m.x_cov);
        let mut done = true;
        let mut violation = 0.0f64;
        for t in 0..t_max {
            let (k, eps) = (kl[t], kl_step[t]);
            violation = violation.max((k - eps) / eps);
            // The backward pass may have raised η_t for positive definiteness.
            eta[t] = e[t];
            // Steps are coupled (through V_{t+1} and the state distribution), so each
            // step takes its own secant step on log KL_t against log η_t from its last
            // two iterates; without a usable slope it assumes KL_t ∝ 1/η_t.
            let above = k > eps * (1.0 + cfg.tolerance) && eta[t] < cfg.max_eta;
            let below = k < eps * (1.0 - cfg.tolerance)
                && eta[t] > cfg.min_eta * (1.0 + 1e-9)
                && !pinned[t];
            let (le, lk) = (eta[t].ln(), k.max(f64::MIN_POSITIVE).ln());
            if above || below {
                done = false;
                eta[t] = secant_ln_eta(le, lk, eps.ln(), prev[t])
                    .exp()
                    .clamp(cfg.min_eta, cfg.max_eta);
            }
            prev[t] = Some((le, lk));
        }
        if done {
            // An unmeasurable KL (held at the reference, η_t at its largest) is not met.
            let converged = kl.iter().all(|k| k.is_finite());
            return LqrResult {
                controller: c,
                eta: e,
                kl,
                iterations,
                converged,
            };
        }
        // Not there yet: remember the feasible iterate with the largest steps, else the
        // least violating one.
        let feasible = violation <= cfg.tolerance;
        let score = if feasible {
            -kl.iter().sum::<f64>()
        } else {
            violation
        };
        let better = best.as_ref().is_none_or(|b| match (feasible, b.feasible) {
            (true, false) => true,
            (false, true) => false,
            _ => score < b.score,
        });
        if better {
            best = Some(Iterate {
                feasible,
                score,
                result: LqrResult {
                    controller: c,
                    eta: e,
                    kl,
                    iterations: 0,
                    converged: false,
                },
            });
        }
    }
    let mut result = best.expect("at least one backward pass").result;
    result.iterations = iterations;
    result
}

/// The best unconverged iterate so far: feasible ones rank above infeasible ones, then by
/// `score` (minus the KL sum if feasible, else the worst relative violation; lower wins).
struct Iterate {
    feasible: bool,
    score: f64,
    result: LqrResult,
}

/// Next log η_t: the secant root of log KL_t − log ε_t from this iterate (`ln_eta`, `ln_kl`)
/// and the previous one, at most a decade away.
fn secant_ln_eta(ln_eta: f64, ln_kl: f64, ln_eps: f64, prev: Option<(f64, f64)>) -> f64 {
    let slope = match prev {
        Some((pe, pk)) if (ln_eta - pe).abs() > 1e-9 => {
            let s = (ln_kl - pk) / (ln_eta - pe);
            // KL_t falls as η_t grows; a flat or rising secant (coupling noise) is ignored.
            if s < -0.05 { s } else { -1.0 }
        }
        _ => -1.0,
    };
    ln_eta + ((ln_eps - ln_kl) / slope).clamp(-LN_10, LN_10)
}
