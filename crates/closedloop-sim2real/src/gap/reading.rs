//! What a hypothesised sensor reported, read back from the recording for a shooting
//! anchor ([`super::shoot`]): the observation minus the hypothesised bias, moved on by the
//! dimension's own delay — from that frame and earlier ones only, never a later one,
//! which the prediction is scored against. It does not simulate anything.

use super::shoot::Runtime;

/// The sensor delay every observed dimension shares, if they all have the same one (s).
pub(super) fn common_delay(rt: &Runtime) -> f64 {
    let first = rt.sensor_delay_s.first().copied().unwrap_or(0.0).max(0.0);
    if rt
        .sensor_delay_s
        .iter()
        .all(|d| (d.max(0.0) - first).abs() < 1e-12)
    {
        first
    } else {
        0.0
    }
}

/// For each observed dimension, the dimension holding its rate: a `qpos:<joint>`
/// dimension's `qvel:<joint>`, if observed.
pub(super) fn rate_columns(names: &[String]) -> Vec<Option<usize>> {
    names
        .iter()
        .map(|n| {
            n.strip_prefix("qpos:")
                .and_then(|j| names.iter().position(|m| *m == format!("qvel:{j}")))
        })
        .collect()
}

/// Column `k` of `obs` at fractional frame `x` (linear interpolation, clamped to frames
/// `0..=last`, so that callers can keep to the past).
pub(super) fn at_frame(obs: &[Vec<f64>], k: usize, x: f64, last: usize) -> f64 {
    let x = x.clamp(0.0, last as f64);
    let i = x.floor() as usize;
    let j = (i + 1).min(last);
    let w = x - i as f64;
    obs[i][k] * (1.0 - w) + obs[j][k] * w
}

/// The hypothesised value of every observed dimension at frame `f` on the simulation's
/// clock (which runs `common` s behind the frames), from frames ≤ f only — never a later
/// observation, which the prediction is scored against: the observation minus the bias,
/// moved on by the dimension's own delay beyond the common one — along its joint's
/// observed velocity (trapezoid between now and one delay ago), else along its backward
/// difference.
pub(super) fn corrected(
    obs: &[Vec<f64>],
    f: usize,
    rt: &Runtime,
    common: f64,
    frame_s: f64,
    rate_of: &[Option<usize>],
) -> Vec<f64> {
    (0..obs[f].len())
        .map(|k| {
            let own = own_delay(rt, k, common);
            let step = match rate_of[k] {
                _ if own == 0.0 => 0.0,
                Some(v) => {
                    let now = obs[f][v] - rt.sensor_bias[v];
                    let then = at_frame(obs, v, f as f64 - own / frame_s, f) - rt.sensor_bias[v];
                    0.5 * own * (now + then)
                }
                None if f > 0 => own * (obs[f][k] - obs[f - 1][k]) / frame_s,
                None => 0.0,
            };
            obs[f][k] - rt.sensor_bias[k] + step
        })
        .collect()
}

/// Dimension `k`'s sensor delay beyond the common one (s).
pub(super) fn own_delay(rt: &Runtime, k: usize, common: f64) -> f64 {
    (rt.sensor_delay_s[k].max(0.0) - common).max(0.0)
}
