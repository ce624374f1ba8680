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
//! [`lqr_flm_trajectory`] is the variant with one bound on the trajectory's total KL and a
//! single η (the reference implementation's LQR-FLM baseline and MDGPS default).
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
        let (c, e, kl) = pass(reference, dynamics, cost, eta.clone(), cfg);
        for ((p, forced), asked) in pinned.iter_mut().zip(&e).zip(&eta) {
            *p |= *forced >= cfg.max_eta && *asked < cfg.max_eta;
        }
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

/// LQR-FLM under one KL bound for the whole trajectory, Σ_t KL_t ≤ Σ_t ε_t, with a single
/// dual variable η (the reference's `TrajOptLQRPython` with `cons_per_step` False): the
/// budget goes to the steps where changing the controller pays most. The search brackets
/// log η (from `eta0`'s mean, a decade per step until the total crosses the bound, then
/// secant steps kept inside the bracket) until |Σ KL − Σ ε| ≤ `tolerance`·Σ ε, or the
/// bound is not reached even at the smallest η. Steps whose backward pass needs a larger
/// η for positive definiteness get it (as in [`backward`]).
pub fn lqr_flm_trajectory(
    reference: &Tvlg,
    dynamics: &LinearDynamics,
    cost: &QuadraticCost,
    kl_step: &[f64],
    eta0: &[f64],
    cfg: &LqrConfig,
) -> LqrResult {
    let t_max = reference.horizon();
    let budget: f64 = kl_step.iter().sum();
    let start = eta0.iter().map(|e| e.max(cfg.min_eta).ln()).sum::<f64>() / t_max.max(1) as f64;
    let (mut lo, mut hi): (Option<f64>, Option<f64>) = (None, None);
    let mut ln_eta = start.clamp(cfg.min_eta.ln(), cfg.max_eta.ln());
    let mut prev: Option<(f64, f64)> = None;
    let mut best: Option<(f64, LqrResult)> = None;
    for iterations in 1..=cfg.max_iterations {
        let (c, e, kl) = pass(reference, dynamics, cost, vec![ln_eta.exp(); t_max], cfg);
        let total: f64 = kl.iter().sum();
        let measurable = total.is_finite();
        let total = if measurable { total } else { f64::INFINITY };
        let met = (total - budget).abs() <= cfg.tolerance * budget;
        let inactive = total < budget && ln_eta <= cfg.min_eta.ln() + 1e-9;
        let result = LqrResult {
            controller: c,
            eta: e,
            kl,
            iterations,
            converged: measurable && (met || inactive),
        };
        if result.converged {
            return result;
        }
        // Keep the feasible iterate with the largest total KL (the last one if none is).
        let better_feasible = total <= budget && best.as_ref().is_none_or(|(b, _)| total > *b);
        if better_feasible || (best.is_none() && iterations == cfg.max_iterations) {
            best = Some((total, result));
        }
        // KL falls as η grows: too much KL → raise η. `lo`/`hi` are the tightest η seen
        // with too much / too little KL.
        if total > budget {
            lo = Some(lo.map_or(ln_eta, |l: f64| l.max(ln_eta)));
        } else {
            hi = Some(hi.map_or(ln_eta, |h: f64| h.min(ln_eta)));
        }
        let lk = total.ln();
        let next = if total.is_finite() {
            secant_ln_eta(ln_eta, lk, budget.ln(), prev)
        } else {
            ln_eta + LN_10
        };
        prev = total.is_finite().then_some((ln_eta, lk));
        ln_eta = match (lo, hi) {
            (Some(l), Some(h)) if next <= l || next >= h => 0.5 * (l + h),
            _ => next,
        }
        .clamp(cfg.min_eta.ln(), cfg.max_eta.ln());
        if let (Some(l), Some(h)) = (lo, hi)
            && h - l < 1e-6
        {
            break;
        }
    }
    let mut r = best.map(|b| b.1).unwrap_or_else(|| {
        let (c, e, kl) = pass(reference, dynamics, cost, vec![cfg.max_eta; t_max], cfg);
        LqrResult {
            controller: c,
            eta: e,
            kl,
            iterations: 0,
            converged: false,
        }
    });
    r.iterations = cfg.max_iterations;
    r.converged = false;
    r
}

/// One backward pass with duals `eta` (raised where positive definiteness needs it), and
/// the new controller's per-step KL against `reference` under its own state marginals.
fn pass(
    reference: &Tvlg,
    dynamics: &LinearDynamics,
    cost: &QuadraticCost,
    mut eta: Vec<f64>,
    cfg: &LqrConfig,
) -> (Tvlg, Vec<f64>, Vec<f64>) {
    let c = backward(reference, dynamics, cost, &mut eta, cfg);
    let m = forward(&c, dynamics);
    let kl = kl_per_step(&c, reference, &m.x_mean, &m.x_cov);
    (c, eta, kl)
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
