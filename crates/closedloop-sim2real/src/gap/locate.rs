//! Where the gap lies: each observed dimension's share of the residual, each phase's share
//! against its share of the frames, and the time from which the residual stands above the
//! noise floor.
//!
//! Phases (a frame can be in several; `free` is a frame in none of the others):
//! - `contact`: the simulation had an active contact during the frame;
//! - `velocity_reversal`: an observed joint velocity changes sign within ±2 frames while
//!   moving (above 5 % of its RMS);
//! - `high_acceleration`: an observed joint acceleration exceeds 1.5 × its RMS.
//!
//! Joint velocities are the `qvel:` dimensions, or differenced `qpos:` dimensions when the
//! dataset has no velocities. It only describes residuals; it fits nothing.

use super::score::finite_mean;
use crate::recorded::RealData;
use serde::Serialize;

/// One dimension's share.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DimShare {
    /// Observation name as in the dataset.
    pub name: String,
    /// Share of the total residual.
    pub share: f64,
}

/// One phase's share.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseShare {
    /// `free`, `contact`, `velocity_reversal` or `high_acceleration`.
    pub phase: String,
    /// Share of the compared frames in this phase.
    pub frames: f64,
    /// Share of the residual in this phase.
    pub share: f64,
    /// share / frames: above 1, the gap concentrates in this phase.
    pub lift: f64,
}

/// The localisation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Where {
    /// Dimensions by share, largest first.
    pub dims: Vec<DimShare>,
    /// Joints by their share of the excess generalised-force residual (the nominal model's
    /// one-frame velocity errors through M(q)), largest first: where a missing force acts.
    /// Empty without observed joint velocities.
    pub joints: Vec<super::forces::JointShare>,
    /// Phases by lift, largest first (phases without frames left out).
    pub phases: Vec<PhaseShare>,
    /// First time (s from the episode start) at which the episode-averaged residual,
    /// smoothed over one shooting segment, exceeds twice the noise floor; `None` if never.
    pub onset_s: Option<f64>,
}

const PHASES: [&str; 4] = ["free", "contact", "velocity_reversal", "high_acceleration"];

/// Joint-velocity signals of one episode (one vector per signal).
fn velocities(data: &RealData, obs: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let frame_s = 1.0 / data.fps;
    let qvel: Vec<usize> = (0..data.names.len())
        .filter(|&k| data.names[k].starts_with("qvel:"))
        .collect();
    if !qvel.is_empty() {
        return qvel
            .iter()
            .map(|&k| obs.iter().map(|o| o[k]).collect())
            .collect();
    }
    (0..data.names.len())
        .filter(|&k| data.names[k].starts_with("qpos:"))
        .map(|k| {
            let n = obs.len();
            (0..n)
                .map(|f| {
                    let (a, b) = (f.saturating_sub(1), (f + 1).min(n - 1));
                    (obs[b][k] - obs[a][k]) / (frame_s * (b - a).max(1) as f64)
                })
                .collect()
        })
        .collect()
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    (s / n.max(1) as f64).sqrt()
}

/// Per frame of each episode: membership of the four phases, in [`PHASES`] order.
pub fn phases(data: &RealData, episodes: &[usize], contact: &[Vec<bool>]) -> Vec<Vec<[bool; 4]>> {
    let frame_s = 1.0 / data.fps;
    let vels: Vec<Vec<Vec<f64>>> = episodes
        .iter()
        .map(|&e| velocities(data, &data.episodes[e].obs))
        .collect();
    let accel = |v: &[f64], f: usize| {
        let (a, b) = (f.saturating_sub(1), (f + 1).min(v.len() - 1));
        (v[b] - v[a]) / (frame_s * (b - a).max(1) as f64)
    };
    let nsig = vels.first().map_or(0, Vec::len);
    let v_rms: Vec<f64> = (0..nsig)
        .map(|s| rms(vels.iter().flat_map(|e| e[s].iter().copied())))
        .collect();
    let a_rms: Vec<f64> = (0..nsig)
        .map(|s| {
            rms(vels
                .iter()
                .flat_map(|e| (0..e[s].len()).map(|f| accel(&e[s], f))))
        })
        .collect();
    vels.iter()
        .zip(contact)
        .map(|(ev, c)| {
            (0..c.len())
                .map(|f| {
                    let mut m = [false; 4];
                    m[1] = c[f];
                    for (s, v) in ev.iter().enumerate() {
                        let (a, b) = (f.saturating_sub(2), (f + 2).min(v.len() - 1));
                        let moving = v[a].abs().max(v[b].abs()) > 0.05 * v_rms[s];
                        m[2] |= v[a] * v[b] < 0.0 && moving;
                        m[3] |= accel(v, f).abs() > 1.5 * a_rms[s];
                    }
                    m[0] = !(m[1] || m[2] || m[3]);
                    m
                })
                .collect()
        })
        .collect()
}

/// Localises the residual `tables` (one per episode of `episodes`, as from
/// [`super::evaluate::Evaluator::tables`]) given the noise floor and shooting horizon.
pub fn locate(
    data: &RealData,
    episodes: &[usize],
    tables: &[Vec<Vec<f64>>],
    contact: &[Vec<bool>],
    floor: f64,
    horizon: usize,
) -> Where {
    let n = data.names.len();
    let shares = super::score::dimension_shares(tables, n);
    let mut dims: Vec<DimShare> = data
        .names
        .iter()
        .zip(&shares)
        .map(|(name, &share)| DimShare {
            name: name.clone(),
            share,
        })
        .collect();
    dims.sort_by(|a, b| b.share.total_cmp(&a.share));
    let member = phases(data, episodes, contact);
    let (mut frames, mut resid) = ([0.0f64; 4], [0.0f64; 4]);
    let (mut all_frames, mut all_resid) = (0.0f64, 0.0f64);
    for (t, m) in tables.iter().zip(&member) {
        for (row, ph) in t.iter().zip(m) {
            if row[0].is_nan() {
                continue;
            }
            let r: f64 = row.iter().filter(|v| v.is_finite()).sum();
            all_frames += 1.0;
            all_resid += r;
            for p in 0..4 {
                if ph[p] {
                    frames[p] += 1.0;
                    resid[p] += r;
                }
            }
        }
    }
    let mut phases: Vec<PhaseShare> = (0..4)
        .filter(|&p| frames[p] > 0.0)
        .map(|p| {
            let fs = frames[p] / all_frames.max(1.0);
            let rs = resid[p] / all_resid.max(1e-300);
            PhaseShare {
                phase: PHASES[p].into(),
                frames: fs,
                share: rs,
                lift: rs / fs,
            }
        })
        .collect();
    phases.sort_by(|a, b| b.lift.total_cmp(&a.lift));
    let prof = profile(tables);
    let total: Vec<f64> = prof
        .iter()
        .map(|r| r.iter().sum::<f64>() / n.max(1) as f64)
        .collect();
    let w = horizon.max(1);
    // (A window without finite values has a NaN mean, which is never above.)
    let onset = (0..total.len())
        .find(|&f| finite_mean(total[f..(f + w).min(total.len())].iter().copied()) > 2.0 * floor);
    Where {
        dims,
        joints: vec![],
        phases,
        onset_s: onset.map(|f| f as f64 / data.fps),
    }
}

/// Per frame index: each dimension's residual averaged over the episodes that have that
/// frame (NaN at frames that are anchors in every episode).
pub fn profile(tables: &[Vec<Vec<f64>>]) -> Vec<Vec<f64>> {
    let len = tables.iter().map(Vec::len).max().unwrap_or(0);
    let dims = tables
        .iter()
        .find_map(|t| t.first().map(Vec::len))
        .unwrap_or(0);
    (0..len)
        .map(|f| {
            (0..dims)
                .map(|k| finite_mean(tables.iter().filter_map(|t| t.get(f).map(|r| r[k]))))
                .collect()
        })
        .collect()
}
