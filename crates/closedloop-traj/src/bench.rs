//! Timing of one trajectory-optimisation update without simulation: dynamics fit (GMM
//! prior by EM + per-step NIW regression), an LQR-FLM dual search, and a PI2 update, on
//! fixed sample arrays. The work is made fixed-size (EM runs exactly `em_iterations`, the
//! dual search exactly `lqr_passes` backward/forward/KL passes) so that the NumPy reference
//! (`bench/traj_reference.py`) does the same amount of computation on the same arrays.

use crate::cost::QuadraticCost;
use crate::dynamics::{DynamicsConfig, DynamicsPrior, PriorConfig, fit_dynamics};
use crate::lqr::{LqrConfig, lqr_flm};
use crate::pi2::{Pi2Config, feedforward, pi2_update};
use crate::{Samples, Tvlg};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Fixed work per update.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BenchConfig {
    /// GMM clusters.
    pub clusters: usize,
    /// EM iterations (no early stop).
    pub em_iterations: usize,
    /// LQR backward + forward + KL passes (no early stop).
    pub lqr_passes: usize,
    /// LQR KL bound per step.
    pub lqr_kl: f64,
    /// PI2 KL bound per step.
    pub pi2_kl: f64,
    /// Timed repetitions (the median is reported).
    pub reps: usize,
}

impl Default for BenchConfig {
    fn default() -> Self {
        Self {
            clusters: 20,
            em_iterations: 20,
            lqr_passes: 20,
            lqr_kl: 0.2,
            pi2_kl: 1.0,
            reps: 5,
        }
    }
}

/// Median seconds per stage of one update.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UpdateTimes {
    /// GMM prior + per-step regression.
    pub dynamics_s: f64,
    /// LQR-FLM dual search.
    pub lqr_s: f64,
    /// PI2 update.
    pub pi2_s: f64,
    /// Sum of the three medians.
    pub total_s: f64,
}

/// Times `cfg.reps` updates of `c` from `s` with cost approximation `q`.
pub fn time_update(s: &Samples, c: &Tvlg, q: &QuadraticCost, cfg: &BenchConfig) -> UpdateTimes {
    let t_max = c.horizon();
    let points = s.len() * t_max;
    let prior_cfg = PriorConfig {
        max_clusters: cfg.clusters,
        min_points_per_cluster: (points / cfg.clusters.max(1)).max(1),
        max_rollouts: s.len(),
        em_iterations: cfg.em_iterations,
        em_tol: f64::NEG_INFINITY,
        ..PriorConfig::default()
    };
    let lqr_cfg = LqrConfig {
        max_iterations: cfg.lqr_passes,
        tolerance: 0.0,
        ..LqrConfig::default()
    };
    let pi2_cfg = Pi2Config {
        kl_step: cfg.pi2_kl,
        ..Pi2Config::default()
    };
    let (mut dyn_t, mut lqr_t, mut pi2_t) = (Vec::new(), Vec::new(), Vec::new());
    for rep in 0..cfg.reps.max(1) {
        let t0 = Instant::now();
        let mut prior = DynamicsPrior::new(prior_cfg);
        prior.update(&[s], rep as u64);
        let d = fit_dynamics(s, Some(&prior), &DynamicsConfig::default());
        let t1 = Instant::now();
        let r = lqr_flm(
            c,
            &d,
            q,
            &vec![cfg.lqr_kl; t_max],
            &vec![1.0; t_max],
            &lqr_cfg,
        );
        let t2 = Instant::now();
        let ffw = feedforward(c, &s.x, &s.u);
        let p = pi2_update(c, &ffw, &s.cost_to_go(), None, &pi2_cfg);
        let t3 = Instant::now();
        std::hint::black_box((&r.controller, &p.controller));
        dyn_t.push((t1 - t0).as_secs_f64());
        lqr_t.push((t2 - t1).as_secs_f64());
        pi2_t.push((t3 - t2).as_secs_f64());
    }
    let (a, b, c) = (median(dyn_t), median(lqr_t), median(pi2_t));
    UpdateTimes {
        dynamics_s: a,
        lqr_s: b,
        pi2_s: c,
        total_s: a + b + c,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
