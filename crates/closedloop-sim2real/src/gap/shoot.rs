//! Multiple-shooting prediction of a recorded episode under a hypothesis about the real
//! system: model overrides (friction, damping, mass, …) plus effects outside the model —
//! command delay and deadzone per actuator, sensor bias and delay per observed dimension.
//!
//! Replaying a whole feedback-controlled episode open loop diverges even with a perfect
//! model (an arm under gravity is open-loop unstable and the first observed state is
//! noisy), so the episode is cut into segments of [`ShootConfig::horizon`] frames: at each
//! segment's start the simulator's observed joint coordinates are set from the observation
//! (corrected for the hypothesised sensor bias and delay; unobserved coordinates are
//! carried over from the previous segment) and the recorded commands are replayed, through
//! the hypothesised actuator delay and deadzone, for the rest of the segment.
//!
//! Commands before the first frame are taken as the first frame's (the robot held its
//! first command while at rest). It does not score predictions; see the callers.

use crate::Sim2RealError;
use crate::recorded::{RealData, RealEpisode};
use closedloop_sim::{Override, Scene, Shooter};

/// Effects that are not model parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Runtime {
    /// Per actuator: how much later a command takes effect (s).
    pub actuator_delay_s: Vec<f64>,
    /// Per actuator: commands with |u| ≤ d give 0, others u − sign(u)·d (command units).
    pub deadzone: Vec<f64>,
    /// Per observed dimension: what the sensor adds to the true value (its unit).
    pub sensor_bias: Vec<f64>,
    /// Per observed dimension: how old the reported value is (s).
    pub sensor_delay_s: Vec<f64>,
}

impl Runtime {
    /// No effects, for `nu` actuators and `nobs` observed dimensions.
    pub fn none(nu: usize, nobs: usize) -> Self {
        Self {
            actuator_delay_s: vec![0.0; nu],
            deadzone: vec![0.0; nu],
            sensor_bias: vec![0.0; nobs],
            sensor_delay_s: vec![0.0; nobs],
        }
    }
}

/// Multiple-shooting settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootConfig {
    /// Frames per segment (re-anchoring period).
    pub horizon: usize,
}

impl Default for ShootConfig {
    /// 10 frames: 0.2 s at 50 Hz — long enough for friction, damping and delays to show,
    /// short enough that a correct model's prediction does not drift.
    fn default() -> Self {
        Self { horizon: 10 }
    }
}

/// The value of column `k` at (fractional) frame `x` of `obs`, linearly interpolated and
/// clamped to the episode.
fn at_frame(obs: &[Vec<f64>], k: usize, x: f64) -> f64 {
    let last = obs.len() - 1;
    let x = x.clamp(0.0, last as f64);
    let i = (x.floor() as usize).min(last);
    let j = (i + 1).min(last);
    let w = x - i as f64;
    obs[i][k] * (1.0 - w) + obs[j][k] * w
}

/// The hypothesised true value of every observed dimension at frame `f`: the observation
/// `delay` later, minus the bias.
fn corrected(obs: &[Vec<f64>], f: usize, rt: &Runtime, frame_s: f64) -> Vec<f64> {
    (0..obs[f].len())
        .map(|k| at_frame(obs, k, f as f64 + rt.sensor_delay_s[k] / frame_s) - rt.sensor_bias[k])
        .collect()
}

fn deadzone(u: f64, d: f64) -> f64 {
    if d <= 0.0 {
        u
    } else {
        u.signum() * (u.abs() - d).max(0.0)
    }
}

/// Predicted observations of `ep` (one row per frame, as `ep.obs`) on `scene` with
/// `overrides` and `runtime`; segment starts reproduce the (hypothesis-corrected)
/// observation by construction. A diverged simulation is an error.
pub fn predict(
    scene: &Scene,
    overrides: &[Override],
    rt: &Runtime,
    data: &RealData,
    ep: &RealEpisode,
    cfg: ShootConfig,
) -> Result<Vec<Vec<f64>>, Sim2RealError> {
    let mut sim = Shooter::new(scene, overrides, &data.names)?;
    let (nu, nobs, frames) = (sim.nu(), data.names.len(), ep.obs.len());
    if rt.actuator_delay_s.len() != nu
        || rt.deadzone.len() != nu
        || rt.sensor_bias.len() != nobs
        || rt.sensor_delay_s.len() != nobs
    {
        return Err(Sim2RealError::Config(format!(
            "runtime effects sized for {} actuators / {} observations; the data has {nu} / {nobs}",
            rt.actuator_delay_s.len(),
            rt.sensor_bias.len()
        )));
    }
    let dt = sim.timestep();
    let frame_s = dt * data.frame_skip as f64;
    let delay_steps: Vec<usize> = rt
        .actuator_delay_s
        .iter()
        .map(|d| (d.max(0.0) / dt).round() as usize)
        .collect();
    // The command applied at simulator step s (from the episode's start).
    let command = |s: usize, a: usize| -> f64 {
        let issued = s.saturating_sub(delay_steps[a]) / data.frame_skip;
        deadzone(ep.actions[issued.min(frames - 1)][a], rt.deadzone[a])
    };
    let sensor_delay_steps: Vec<usize> = rt
        .sensor_delay_s
        .iter()
        .map(|d| (d.max(0.0) / dt).round() as usize)
        .collect();
    let max_lag = sensor_delay_steps.iter().copied().max().unwrap_or(0);
    let horizon = cfg.horizon.max(1);
    let mut pred = vec![vec![0.0; nobs]; frames];
    let mut ctrl = vec![0.0; nu];
    for start in (0..frames).step_by(horizon) {
        let anchor = corrected(&ep.obs, start, rt, frame_s);
        if start == 0 {
            sim.start(
                ep.initial_qpos.as_deref(),
                ep.initial_qvel.as_deref(),
                &anchor,
            )?;
        } else {
            sim.anchor(&anchor, true);
        }
        // True readings per simulator step since the anchor, for delayed sensors.
        let mut history: Vec<Vec<f64>> = vec![anchor.clone()];
        let reported = |history: &[Vec<f64>]| -> Vec<f64> {
            (0..nobs)
                .map(|k| {
                    let lag = sensor_delay_steps[k].min(history.len() - 1);
                    history[history.len() - 1 - lag][k] + rt.sensor_bias[k]
                })
                .collect()
        };
        // At the anchor the reported value is the observation itself.
        pred[start] = ep.obs[start].clone();
        let end = (start + horizon).min(frames);
        for f in start..end.saturating_sub(1) {
            for sub in 0..data.frame_skip {
                let s = f * data.frame_skip + sub;
                for (a, c) in ctrl.iter_mut().enumerate() {
                    *c = command(s, a);
                }
                sim.step(&ctrl)?;
                history.push(sim.read());
                if history.len() > max_lag + 1 {
                    history.remove(0);
                }
            }
            pred[f + 1] = reported(&history);
        }
    }
    Ok(pred)
}
