//! PILQR (thesis Sec. 3.4, Algorithm 2): a model-based LQR-FLM step on the quadratic cost
//! approximation followed by a model-free PI2 step on what that approximation misses.
//!
//! 1. The approximated cost ĉ of each rollout is what the *sampling* controller would have
//!    incurred under the fitted dynamics with the same noise ε_i (Eq. 3.7, Sec. 3.4.3),
//!    starting from the fitted initial-state mean; the residual is c̃ = c − ĉ.
//! 2. The LQR KL step ε_t = base_t · m_t is adapted per step from the residual-to-total
//!    cost-to-go ratio ρ_t (Sec. 3.4.4): ρ_t > `ratio_decrease` halves m_t (the model is
//!    poor, lean on PI2), ρ_t < `ratio_increase` doubles it, within [min_mult, max_mult]
//!    (the reference's `res_percent` rule; [`StepRule::Const`], its `const`, keeps m_t = 1).
//! 3. The PI2 temperatures η_t come from the dual (Eq. 3.4) on the *total* costs-to-go.
//! 4. LQR-FLM gives p̂ (Eq. 3.6); PI2 then re-weights the re-parametrised controls
//!    û_{i,t} = K̂_t x_{i,t} + k̂_t + L̂_t ε_{i,t} by the residual costs-to-go (Eq. 3.5).
//!
//! On a linear system with quadratic cost the residuals vanish and PILQR reduces to
//! LQR-FLM plus a re-estimation of the covariance from the re-parametrised samples.

use crate::cost::QuadraticCost;
use crate::dynamics::LinearDynamics;
use crate::lqr::{LqrConfig, LqrResult, lqr_flm};
use crate::pi2::{Pi2Config, pi2_update, temperature};
use crate::samples::cost_to_go;
use crate::{Samples, Tvlg};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// How PILQR adapts its LQR step multipliers m_t (the reference's `step_rule`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StepRule {
    /// By the residual ratio ρ_t (`res_percent`, the reference's default).
    #[default]
    ResPercent,
    /// m_t stays at 1 (`const`, the reference's door experiment).
    Const,
}

/// PILQR settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PilqrConfig {
    /// How the step multipliers adapt.
    #[serde(default)]
    pub step_rule: StepRule,
    /// Base LQR KL step at the first step (nats).
    pub base_kl_start: f64,
    /// Base LQR KL step at the last step (linear in between; the reference used 0.4 → 0.2).
    pub base_kl_end: f64,
    /// Smallest step multiplier at the first and the last step (linear in between; the
    /// reference used 0.01 → 0.5, so late steps keep moving when the model is poor).
    pub min_mult: (f64, f64),
    /// Largest step multiplier at the first and the last step (reference: 10 → 5).
    pub max_mult: (f64, f64),
    /// Residual ratio above which the step shrinks.
    pub ratio_decrease: f64,
    /// Residual ratio below which the step grows.
    pub ratio_increase: f64,
    /// The PI2 stage.
    pub pi2: Pi2Config,
    /// The LQR-FLM stage.
    pub lqr: LqrConfig,
}

impl Default for PilqrConfig {
    fn default() -> Self {
        Self {
            step_rule: StepRule::ResPercent,
            base_kl_start: 0.4,
            base_kl_end: 0.2,
            min_mult: (0.01, 0.5),
            max_mult: (10.0, 5.0),
            ratio_decrease: 0.2,
            ratio_increase: 0.05,
            // The reference PILQR experiments damp the PI2 covariance update strongly
            // (exponent 1/10): PI2 there re-weights LQR's samples by *residual* costs,
            // whose spread can exceed that of the total costs the temperature comes from.
            pi2: Pi2Config {
                covariance: crate::pi2::CovarianceUpdate::Damped(10.0),
                ..Pi2Config::default()
            },
            lqr: LqrConfig::default(),
        }
    }
}

impl PilqrConfig {
    /// base_t for a horizon of T.
    pub fn base_kl(&self, t_max: usize) -> Vec<f64> {
        linspace(self.base_kl_start, self.base_kl_end, t_max)
    }
}

/// n values from `a` to `b`.
fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|t| {
            let s = if n > 1 {
                t as f64 / (n - 1) as f64
            } else {
                0.0
            };
            a + s * (b - a)
        })
        .collect()
}

/// ĉ_{i,t}: the cost rollout i's noise incurs with controller `c` under `d` and `q`.
pub fn approximated_cost(
    s: &Samples,
    c: &Tvlg,
    d: &LinearDynamics,
    q: &QuadraticCost,
) -> Vec<Vec<f64>> {
    let (t_max, dx, du) = (c.horizon(), c.dx(), c.du());
    s.noise
        .iter()
        .map(|eps| {
            let mut x = d.x0_mean.clone();
            let mut out = Vec::with_capacity(t_max + 1);
            for t in 0..t_max {
                let u = c.action(t, x.as_slice(), eps[t].as_slice());
                let mut z = DVector::zeros(dx + du);
                z.rows_mut(0, dx).copy_from(&x);
                z.rows_mut(dx, du).copy_from(&u);
                out.push(q.eval(t, &z));
                x = d.predict(t, &x, &u);
            }
            let mut z = DVector::zeros(dx + du);
            z.rows_mut(0, dx).copy_from(&x);
            out.push(q.eval(t_max, &z));
            out
        })
        .collect()
}

/// ρ_t = mean_i Σ_{j≥t}|c̃_{i,j}| / mean_i Σ_{j≥t}|c_{i,j}|, for t < T.
pub fn residual_ratio(cost: &[Vec<f64>], residual: &[Vec<f64>]) -> Vec<f64> {
    let abs = |m: &[Vec<f64>]| -> Vec<Vec<f64>> {
        cost_to_go(
            &m.iter()
                .map(|r| r.iter().map(|v| v.abs()).collect())
                .collect::<Vec<_>>(),
        )
    };
    let (sc, sr) = (abs(cost), abs(residual));
    let t_max = cost[0].len() - 1;
    (0..t_max)
        .map(|t| {
            let a: f64 = sc.iter().map(|r| r[t]).sum();
            let b: f64 = sr.iter().map(|r| r[t]).sum();
            if a > 0.0 { b / a } else { 0.0 }
        })
        .collect()
}

/// Outcome of a PILQR update.
#[derive(Debug, Clone)]
pub struct PilqrResult {
    /// The new controller.
    pub controller: Tvlg,
    /// The LQR-FLM stage.
    pub lqr: LqrResult,
    /// Step multipliers after adaptation.
    pub step_mult: Vec<f64>,
    /// Residual ratio ρ_t.
    pub residual_ratio: Vec<f64>,
    /// PI2 temperatures.
    pub pi2_eta: Vec<f64>,
}

/// One PILQR update of the controller that produced `s` (`sampler`), constrained against
/// `reference` (the same controller for trajectory optimisation; the global policy's
/// linearisation under MDGPS). `step_mult` and `eta` carry over between iterations; the
/// step rule adapts `step_mult` only when `adapt` (the reference skips it on the first
/// iteration, whose controller no model has produced yet).
#[allow(clippy::too_many_arguments)]
pub fn pilqr_update(
    sampler: &Tvlg,
    reference: &Tvlg,
    s: &Samples,
    d: &LinearDynamics,
    q: &QuadraticCost,
    step_mult: &[f64],
    eta: &[f64],
    adapt: bool,
    cfg: &PilqrConfig,
) -> PilqrResult {
    let t_max = sampler.horizon();
    let approx = approximated_cost(s, sampler, d, q);
    let residual: Vec<Vec<f64>> = s
        .cost
        .iter()
        .zip(&approx)
        .map(|(c, a)| c.iter().zip(a).map(|(x, y)| x - y).collect())
        .collect();
    let ratio = residual_ratio(&s.cost, &residual);
    if tracing::enabled!(tracing::Level::DEBUG) {
        let fin: Vec<f64> = s
            .cost
            .iter()
            .zip(&approx)
            .map(|(c, a)| (c[t_max] - a[t_max]).abs())
            .collect();
        let r0: Vec<String> = ratio
            .iter()
            .step_by(10)
            .map(|r| format!("{r:.2}"))
            .collect();
        let clipped =
            s.u.iter()
                .flatten()
                .flat_map(|u| u.iter())
                .filter(|v| v.abs() >= 0.999999)
                .count() as f64
                / (s.len() * t_max * s.du()) as f64;
        tracing::debug!(
            ?r0,
            clipped,
            final_abs_res = fin.iter().sum::<f64>() / fin.len() as f64,
            final_cost = s.cost.iter().map(|c| c[t_max]).sum::<f64>() / fin.len() as f64,
            "residuals"
        );
    }
    let lo = linspace(cfg.min_mult.0, cfg.min_mult.1, t_max);
    let hi = linspace(cfg.max_mult.0, cfg.max_mult.1, t_max);
    let mult: Vec<f64> = (0..t_max)
        .map(|t| {
            let f = if !adapt || cfg.step_rule == StepRule::Const {
                1.0
            } else if ratio[t] > cfg.ratio_decrease {
                0.5
            } else if ratio[t] < cfg.ratio_increase {
                2.0
            } else {
                1.0
            };
            (step_mult[t] * f).clamp(lo[t], hi[t])
        })
        .collect();
    let kl_step: Vec<f64> = cfg
        .base_kl(t_max)
        .iter()
        .zip(&mult)
        .map(|(b, m)| b * m)
        .collect();
    let total_s = s.cost_to_go();
    let pi2_eta: Vec<f64> = (0..t_max)
        .map(|t| {
            let c: Vec<f64> = total_s.iter().map(|r| r[t]).collect();
            temperature(&c, cfg.pi2.kl_step, cfg.pi2.min_temperature)
        })
        .collect();
    let lqr = lqr_flm(reference, d, q, &kl_step, eta, &cfg.lqr);
    let hat = &lqr.controller;
    // Re-parametrised feed-forward controls of p̂: k̂_t + L̂_t ε_{i,t}.
    let ffw: Vec<Vec<DVector<f64>>> = s
        .noise
        .iter()
        .map(|eps| {
            (0..t_max)
                .map(|t| &hat.offsets[t] + hat.chol(t) * &eps[t])
                .collect()
        })
        .collect();
    // Where the model's prediction overflowed, its residual says nothing: those rollouts
    // get no residual (they are weighted by the LQR stage alone).
    let residual: Vec<Vec<f64>> = residual
        .into_iter()
        .map(|r| {
            if r.iter().all(|v| v.is_finite()) {
                r
            } else {
                vec![0.0; r.len()]
            }
        })
        .collect();
    let res_s = cost_to_go(&residual);
    let pi2 = pi2_update(hat, &ffw, &res_s, Some(&pi2_eta), &cfg.pi2);
    if tracing::enabled!(tracing::Level::DEBUG) {
        let shift = |a: &Tvlg, b: &Tvlg| -> f64 {
            (0..t_max)
                .map(|t| (&a.offsets[t] - &b.offsets[t]).norm())
                .sum::<f64>()
                / t_max as f64
        };
        let ess = pi2
            .weights
            .iter()
            .map(|w| 1.0 / w.iter().map(|v| v * v).sum::<f64>())
            .sum::<f64>()
            / t_max as f64;
        let var = |c: &Tvlg| (0..t_max).map(|t| c.cov(t).trace()).sum::<f64>() / t_max as f64;
        tracing::debug!(
            lqr_shift = shift(hat, sampler),
            pi2_shift = shift(&pi2.controller, hat),
            ess,
            var_old = var(sampler),
            var_lqr = var(hat),
            var_new = var(&pi2.controller),
            "pilqr update"
        );
    }
    PilqrResult {
        controller: pi2.controller,
        lqr,
        step_mult: mult,
        residual_ratio: ratio,
        pi2_eta,
    }
}
