//! The noise model of the verdict's parametric bootstrap: white measurement noise per
//! observed dimension *and* white process noise — a generalised force per degree of
//! freedom, drawn each frame — that enters the loop: it moves the state, which the
//! recorded (feedback) commands and the following frames carry on. A correct model's
//! prediction error grows with the lag from its anchor differently under the two: anchor
//! noise is carried along (about flat in velocity), process noise accumulates (a random
//! walk in velocity). So the lag profile of the error variance over the first
//! [`LAGS`] frames after each anchor identifies both, per dimension and per dof.
//!
//! Method: the corrected model predicts every episode in segments as long as the test's
//! (at least `LAGS + 1` frames); the robust (median-based) error variance `v[k][lag]` of
//! each dimension at each lag is the data. Each noise source alone — measurement noise on
//! one dimension at its current level, process noise on one dof at a unit scale — is
//! simulated once over the same segments, giving its variance response by the same
//! robust estimator (under contact a perturbed anchor gives a few large errors that a
//! mean square would count and the data's median does not). Bounded least squares
//! (relative residuals, the bounds of [`super::noise_bounds`]) of `v` over the first
//! [`LAGS`] lags on these responses gives each source's variance multiplier. It is a
//! linearisation (small noise), and at short lags a model error looks like noise: the
//! verdict's test then judges the longer shooting horizon, where the two part. The
//! process part is then scaled down until, at the test's horizon, noise alone predicts
//! no more error than the data show (within [`CAP_TOLERANCE`]) — a null that errs
//! towards rejecting rather than towards accepting a model.
//! It does not decide anything; see [`super::bootstrap`].

use super::evaluate::{Evaluator, Realized};
use super::noise_bounds::NoiseBounds;
use super::quantise::{self, Grid};
use super::score::{add_noise, robust_variance};
use super::shoot::{Disturbance, ShootConfig, predict_disturbed};
use crate::recorded::RealData;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use closedloop_sim::Shooter;
use rayon::prelude::*;
use serde::Serialize;

/// Frames after an anchor whose errors calibrate the noise model.
pub const LAGS: usize = 6;
/// How far (relative) the noise alone may predict above the observed error variance at
/// the test's horizon: a robust variance from a few hundred segments is good to ~10 %.
pub const CAP_TOLERANCE: f64 = 0.25;
/// Share of a dimension's observed variance the process part must reach there for that
/// dimension to cap it.
pub const CAP_REACH: f64 = 0.05;

/// Measurement and process noise levels.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseModel {
    /// Per observed dimension: measurement noise σ (its unit).
    pub measurement: Vec<f64>,
    /// Per dof: process noise, the standard deviation of a generalised force held over
    /// one frame (N or N·m).
    pub process: Vec<f64>,
    /// Per observed dimension: the grid its readings sit on, if any ([`super::quantise`]);
    /// its rounding error is part of `measurement`.
    pub grid: Vec<Option<Grid>>,
}

impl NoiseModel {
    /// Measurement noise only, with `data`'s reading grids.
    pub fn measurement_only(sigma: &[f64], nv: usize, data: &RealData) -> Self {
        Self {
            measurement: sigma.to_vec(),
            process: vec![0.0; nv],
            grid: quantise::detect(data),
        }
    }

    /// Adds fresh measurement noise to `rows` (one per frame), drawn row by row from
    /// `rng`: white noise, then each gridded dimension snapped to its grid with the white
    /// part reduced by the rounding's own variance.
    pub fn measure(&self, rows: &mut [Vec<f64>], rng: &mut closedloop_core::seed::Rng) {
        let white: Vec<f64> = self
            .measurement
            .iter()
            .zip(&self.grid)
            .map(|(s, g)| g.map_or(*s, |g| (s * s - g.variance()).max(0.0).sqrt()))
            .collect();
        add_noise(rows, &white, rng);
        for row in rows {
            for (v, g) in row.iter_mut().zip(&self.grid) {
                if let Some(g) = g {
                    *v = g.snap(*v);
                }
            }
        }
    }
}

/// Per (dimension, lag): mean squared difference between two predictions.
type Profile = Vec<Vec<f64>>;

/// Fits the noise model of hypothesis `h` on `episodes`, starting from the measurement
/// levels of `ev.sigma`; `None` if the scene diverged.
pub fn fit(
    ev: &Evaluator<'_>,
    h: &Realized,
    episodes: &[usize],
    bounds: &NoiseBounds,
    seed: u64,
) -> Option<NoiseModel> {
    let data = ev.data;
    let n = data.names.len();
    // Segments as long as the test's: the first LAGS lags calibrate, the last one caps.
    let cfg = ShootConfig {
        horizon: ev.shoot.horizon.max(LAGS + 1),
        burn_in: ev.shoot.burn_in,
    };
    let lags = cfg.horizon - 1;
    let lag = |f: usize| -> Option<usize> {
        if !cfg.is_scored(f) {
            return None;
        }
        let l = (f - cfg.burn_in) % cfg.horizon;
        (1..=lags).contains(&l).then_some(l - 1)
    };
    let run = |e: usize, obs: Option<&[Vec<f64>]>, forces: Option<&[Vec<f64>]>| {
        let mut ep = data.episodes[e].clone();
        if let Some(o) = obs {
            ep.obs = o.to_vec();
        }
        let d = Disturbance { forces, lead_in: 0 };
        predict_disturbed(ev.scene, &h.0, &h.1, data, &ep, cfg, ev.commands, d).ok()
    };
    let base: Vec<Vec<Vec<f64>>> = episodes
        .par_iter()
        .map(|&e| run(e, None, None).map(|p| p.obs))
        .collect::<Option<_>>()?;
    // The data: robust error variance per dimension and lag.
    let mut observed: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); lags]; n];
    for (p, &e) in base.iter().zip(episodes) {
        let obs = &data.episodes[e].obs;
        for (f, (pf, of)) in p.iter().zip(obs).enumerate() {
            if let Some(l) = lag(f) {
                for k in 0..n {
                    observed[k][l].push((pf[k] - of[k]).abs());
                }
            }
        }
    }
    let observed: Profile = observed
        .into_iter()
        .map(|per| per.into_iter().map(robust_variance).collect())
        .collect();
    // Each source's response by the same robust estimator as the data's: under contact a
    // perturbed anchor (an object set into the table, a finger off the object) gives a
    // few large errors whose mean square would dwarf the typical one the data's median
    // measures, and the fit would then set that source's noise to zero.
    let profile = |moved: Vec<Vec<Vec<f64>>>| -> Profile {
        let mut acc: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); lags]; n];
        for (m, b) in moved.iter().zip(&base) {
            for (f, (mf, bf)) in m.iter().zip(b).enumerate() {
                if let Some(l) = lag(f) {
                    for k in 0..n {
                        acc[k][l].push((mf[k] - bf[k]).abs());
                    }
                }
            }
        }
        acc.into_iter()
            .map(|per| per.into_iter().map(robust_variance).collect())
            .collect()
    };
    // Responses to measurement noise on each dimension (anchor noise carried on, plus
    // the compared frame's own noise).
    let sigma = &ev.sigma;
    let mut columns: Vec<Profile> = Vec::new();
    for i in 0..n {
        let moved: Vec<Vec<Vec<f64>>> = episodes
            .par_iter()
            .map(|&e| {
                let mut rng = rng_from_seed(seed ^ 0x4E01 ^ ((i as u64) << 20) ^ e as u64);
                let mut obs = data.episodes[e].obs.clone();
                for row in &mut obs {
                    row[i] += sigma[i] * standard_normal(&mut rng);
                }
                run(e, Some(&obs), None).map(|p| p.obs)
            })
            .collect::<Option<_>>()?;
        let mut col = profile(moved);
        col[i].iter_mut().for_each(|v| *v += sigma[i].powi(2));
        columns.push(col);
    }
    // Responses to a unit-scale process noise on each dof: the force that changes the
    // velocity by about one velocity-noise level per frame.
    let scales = unit_forces(ev, episodes.first().copied()?)?;
    let nv = scales.len();
    let frames = |e: usize| data.episodes[e].obs.len();
    for (j, &s) in scales.iter().enumerate() {
        let moved: Vec<Vec<Vec<f64>>> = episodes
            .par_iter()
            .map(|&e| {
                let mut rng = rng_from_seed(seed ^ 0x9F02 ^ ((j as u64) << 20) ^ e as u64);
                let forces: Vec<Vec<f64>> = (0..frames(e))
                    .map(|_| {
                        let mut row = vec![0.0; nv];
                        row[j] = s * standard_normal(&mut rng);
                        row
                    })
                    .collect();
                run(e, None, Some(&forces)).map(|p| p.obs)
            })
            .collect::<Option<_>>()?;
        columns.push(profile(moved));
    }
    let short: Vec<Profile> = columns
        .iter()
        .map(|c| c.iter().map(|r| r[..LAGS].to_vec()).collect())
        .collect();
    let short_obs: Profile = observed.iter().map(|r| r[..LAGS].to_vec()).collect();
    // The bounds in multiplier units: measurement columns were simulated at `sigma`,
    // process columns at `scales`.
    let limits: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let (lo, hi) = bounds.measurement[i];
            ((lo / sigma[i]).powi(2), (hi / sigma[i]).powi(2))
        })
        .chain((0..nv).map(|j| {
            let hi = bounds.process.get(j).copied().unwrap_or(f64::INFINITY);
            (0.0, (hi / scales[j].max(1e-300)).powi(2))
        }))
        .collect();
    let mut coef = nnls_bounded(&short, &short_obs, &limits);
    // At the test's horizon the noise alone must not predict more error than the data
    // show (a model error only adds to it): scale the process part down until it fits
    // under every dimension's observed variance at the last lag, within the robust
    // estimates' sampling error ([`CAP_TOLERANCE`]); dimensions the process part barely
    // reaches cannot bind (their measurement part alone may sit a little above the data).
    let last = lags - 1;
    let cap = (0..n)
        .filter_map(|k| {
            let meas: f64 = (0..n).map(|i| coef[i] * columns[i][k][last]).sum();
            let proc: f64 = (0..nv).map(|j| coef[n + j] * columns[n + j][k][last]).sum();
            let room = observed[k][last] * (1.0 + CAP_TOLERANCE) - meas;
            (proc > CAP_REACH * observed[k][last]).then(|| (room.max(0.0) / proc).min(1.0))
        })
        .fold(1.0f64, f64::min);
    for c in coef.iter_mut().skip(n) {
        *c *= cap;
    }
    let measurement: Vec<f64> = (0..n)
        .map(|i| (sigma[i] * coef[i].sqrt()).max(1e-3 * sigma[i]).max(1e-12))
        .collect();
    let process: Vec<f64> = (0..nv).map(|j| scales[j] * coef[n + j].sqrt()).collect();
    Some(NoiseModel {
        measurement,
        process,
        grid: bounds.grid.clone(),
    })
}

/// The nominal scene started at episode `e`'s initial state (for its mass matrix and
/// dof maps); `None` if the scene cannot be loaded.
pub(super) fn started(ev: &Evaluator<'_>, e: usize) -> Option<Shooter> {
    let data = ev.data;
    let ep = data.episodes.get(e)?;
    let mut sim = Shooter::new(ev.scene, &[], &data.names).ok()?;
    sim.start(
        ep.initial_qpos.as_deref(),
        ep.initial_qvel.as_deref(),
        &ep.obs[0],
    )
    .ok()?;
    Some(sim)
}

/// Per dof: M_jj × (a velocity-noise level) / frame time — a generalised force that
/// changes the velocity by about one noise level per frame, from the first episode's
/// initial state; `None` if the scene cannot be loaded.
fn unit_forces(ev: &Evaluator<'_>, e: usize) -> Option<Vec<f64>> {
    let data = ev.data;
    let sim = started(ev, e)?;
    let nv = sim.nv();
    let m = sim.mass_matrix();
    let frame_s = 1.0 / data.fps;
    let vel: Vec<f64> = data
        .names
        .iter()
        .zip(&ev.sigma)
        .filter(|(n, _)| n.starts_with("qvel:"))
        .map(|(_, s)| *s)
        .collect();
    let pos: Vec<f64> = data
        .names
        .iter()
        .zip(&ev.sigma)
        .filter(|(n, _)| n.starts_with("qpos:"))
        .map(|(_, s)| *s / frame_s)
        .collect();
    let level = if vel.is_empty() { &pos } else { &vel };
    let v = level.iter().sum::<f64>() / level.len().max(1) as f64;
    let v = if v > 0.0 { v } else { 1e-3 };
    Some(
        (0..nv)
            .map(|j| (m[j * nv + j].max(1e-9)) * v / frame_s)
            .collect(),
    )
}

/// Least squares of `target` on `columns` with each equation divided by its target
/// (relative residuals) and each coefficient within `limits` (lowest, highest), by cyclic
/// coordinate descent (small problems).
fn nnls_bounded(columns: &[Profile], target: &[Vec<f64>], limits: &[(f64, f64)]) -> Vec<f64> {
    let rows: Vec<(usize, usize)> = (0..target.len())
        .flat_map(|k| (0..target[k].len()).map(move |l| (k, l)))
        .filter(|&(k, l)| target[k][l] > 0.0)
        .collect();
    let a: Vec<Vec<f64>> = columns
        .iter()
        .map(|c| rows.iter().map(|&(k, l)| c[k][l] / target[k][l]).collect())
        .collect();
    let b = vec![1.0; rows.len()];
    let mut x = vec![0.0; columns.len()];
    // Measurement columns start at their current level (multiplier 1).
    let n = target.len();
    for (v, (lo, hi)) in x.iter_mut().zip(limits).take(n) {
        *v = 1.0f64.clamp(*lo, hi.max(*lo));
    }
    let mut r: Vec<f64> = b
        .iter()
        .enumerate()
        .map(|(i, bi)| bi - a.iter().zip(&x).map(|(c, xj)| c[i] * xj).sum::<f64>())
        .collect();
    for _ in 0..20000 {
        let mut moved = 0.0f64;
        for j in 0..x.len() {
            let aa: f64 = a[j].iter().map(|v| v * v).sum();
            if aa <= 0.0 {
                continue;
            }
            let step = a[j].iter().zip(&r).map(|(v, ri)| v * ri).sum::<f64>() / aa;
            let (lo, hi) = limits[j];
            let next = (x[j] + step).clamp(lo, hi.max(lo));
            let d = next - x[j];
            if d != 0.0 {
                for (ri, v) in r.iter_mut().zip(&a[j]) {
                    *ri -= d * v;
                }
                x[j] = next;
                moved = moved.max(d.abs());
            }
        }
        if moved < 1e-13 {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nnls_recovers_nonnegative_mixtures_and_clamps_at_zero() {
        // Two sources with different lag profiles; the target mixes 2× the first and
        // 0.5× the second; a third source would need a negative weight.
        let c1 = vec![vec![1.0, 1.0, 1.0], vec![0.1, 0.1, 0.1]];
        let c2 = vec![vec![0.0, 1.0, 2.0], vec![1.0, 2.0, 4.0]];
        let c3 = vec![vec![1.0, 0.0, 0.0], vec![0.0, 0.0, 1.0]];
        let target: Vec<Vec<f64>> = (0..2)
            .map(|k| (0..3).map(|l| 2.0 * c1[k][l] + 0.5 * c2[k][l]).collect())
            .collect();
        let free = [(0.0, f64::INFINITY); 3];
        let x = nnls_bounded(&[c1, c2, c3], &target, &free);
        assert!(
            (x[0] - 2.0).abs() < 1e-6 && (x[1] - 0.5).abs() < 1e-6,
            "{x:?}"
        );
        assert!(x[2].abs() < 1e-9, "{x:?}");
        // An upper bound on the second holds; the first takes up what it can.
        let capped = [(0.0, f64::INFINITY), (0.0, 0.25), (0.0, f64::INFINITY)];
        let c = [
            vec![vec![1.0, 1.0, 1.0], vec![0.1, 0.1, 0.1]],
            vec![vec![0.0, 1.0, 2.0], vec![1.0, 2.0, 4.0]],
            vec![vec![1.0, 0.0, 0.0], vec![0.0, 0.0, 1.0]],
        ];
        let y = nnls_bounded(&c, &target, &capped);
        assert!((y[1] - 0.25).abs() < 1e-12 && y[0] > 2.0, "{y:?}");
    }
}
