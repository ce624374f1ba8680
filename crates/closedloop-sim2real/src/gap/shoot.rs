//! Multiple-shooting prediction of a recorded episode under a hypothesis about the real
//! system: model overrides (friction, damping, mass, …) plus effects outside the model —
//! command delay and deadzone per actuator, sensor bias and delay per observed dimension.
//!
//! Replaying a whole feedback-controlled episode open loop diverges even with a perfect
//! model (an arm under gravity is open-loop unstable and the first observed state is
//! noisy), so the episode is cut into segments of [`ShootConfig::horizon`] frames: at each
//! segment's start the simulator's observed joint coordinates are set from the observation
//! (corrected for the hypothesised sensor bias and delay from that frame and earlier ones
//! only; unobserved coordinates are carried over from the previous segment) and the recorded commands are replayed, through
//! the hypothesised actuator delay and deadzone, for the rest of the segment.
//!
//! Commands come from the recording ([`Commands::Replay`], open loop within a segment) or
//! from a policy run on the predicted observations ([`Commands::Policy`], closed loop;
//! Sec. 7.4.5: a gap can hide in how the policy reacts to the simulated state).
//!
//! Unknown history: what an actuator received, or a sensor read, before the first frame
//! is not in the recording. The first [`ShootConfig::burn_in`] frames (as long as the
//! longest candidate delay, and the velocity window below) are simulated from frame 0
//! with the first frame's command standing in for the unknown ones, but neither anchored
//! nor scored; the first scored segment starts at the burn-in frame, by which time every
//! applied command and every reading comes from the recording.
//!
//! Position-only joints: where a joint's position is observed and its velocity is not,
//! the anchor's velocity is the slope of a least-squares quadratic through the last
//! [`VELOCITY_WINDOW`] (bias- and delay-corrected) positions — past frames only.
//! It does not score predictions; see the callers.

use super::reading::{common_delay, corrected, own_delay, rate_columns};
use super::velocity::{VELOCITY_WINDOW, slope_weights};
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
    /// Frames at the episode's start that are neither anchors (after frame 0) nor scored:
    /// what an actuator received or a sensor read before the recording began is unknown,
    /// so a delay or a velocity estimate from past positions cannot be judged there. The
    /// first scored segment is anchored at this frame.
    pub burn_in: usize,
}

impl ShootConfig {
    /// Whether frame `f` is a segment start (where the prediction is the observation).
    pub fn is_anchor(&self, f: usize) -> bool {
        f == 0 || (f >= self.burn_in && (f - self.burn_in).is_multiple_of(self.horizon.max(1)))
    }

    /// Whether frame `f`'s prediction is scored.
    pub fn is_scored(&self, f: usize) -> bool {
        f >= self.burn_in && !self.is_anchor(f)
    }

    /// The segment starts of an episode of `frames` frames, in order.
    pub fn anchors(&self, frames: usize) -> Vec<usize> {
        (0..frames).filter(|&f| self.is_anchor(f)).collect()
    }
}

impl Default for ShootConfig {
    /// 10 frames: 0.2 s at 50 Hz — long enough for friction, damping and delays to show,
    /// short enough that a correct model's prediction does not drift; no burn-in.
    fn default() -> Self {
        Self {
            horizon: 10,
            burn_in: 0,
        }
    }
}

/// Where the commands of a prediction come from.
#[derive(Clone, Copy)]
pub enum Commands<'a> {
    /// The recorded commands, open loop.
    Replay,
    /// A policy: reported observation (dataset order) → command (actuator order), run on
    /// the predicted observations from each segment's anchor on.
    Policy(&'a (dyn Fn(&[f64]) -> Vec<f64> + Sync)),
}

/// A predicted episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Predicted reported observations, one row per frame (as the episode's `obs`).
    pub obs: Vec<Vec<f64>>,
    /// Per frame: whether the simulation had an active contact during the frame before it.
    pub contact: Vec<bool>,
    /// With a [`Disturbance::lead_in`]: per frame, the lead-in's prediction where the frame
    /// lies in a segment's lead-in, else the row of `obs`. Empty without one.
    pub lead: Vec<Vec<f64>>,
}

fn deadzone(u: f64, d: f64) -> f64 {
    if d <= 0.0 {
        u
    } else {
        u.signum() * (u.abs() - d).max(0.0)
    }
}

/// Predicted observations of `ep` on `scene` with `overrides` and `runtime`, commands from
/// `commands`; segment starts reproduce the observation by construction. A diverged
/// simulation is an error.
pub fn predict(
    scene: &Scene,
    overrides: &[Override],
    rt: &Runtime,
    data: &RealData,
    ep: &RealEpisode,
    cfg: ShootConfig,
    commands: Commands<'_>,
) -> Result<Prediction, Sim2RealError> {
    predict_disturbed(
        scene,
        overrides,
        rt,
        data,
        ep,
        cfg,
        commands,
        Disturbance::default(),
    )
}

/// What a synthetic recording adds to a prediction ([`super::bootstrap`],
/// [`super::noise_model`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct Disturbance<'a> {
    /// A generalised force `forces[f]` (nv values) acting during frame `f`: process noise.
    pub forces: Option<&'a [Vec<f64>]>,
    /// Frames each segment after the burn-in is started before its anchor (at most the
    /// burn-in): the simulated frames between are returned in [`Prediction::lead`], so a
    /// synthetic recording has a past consistent with its state at the anchor — what an
    /// anchor estimated from past positions reads. The anchor frame's own prediction is
    /// then the simulated value, not the observation.
    pub lead_in: usize,
}

/// [`predict`] under a [`Disturbance`].
#[allow(clippy::too_many_arguments)]
pub fn predict_disturbed(
    scene: &Scene,
    overrides: &[Override],
    rt: &Runtime,
    data: &RealData,
    ep: &RealEpisode,
    cfg: ShootConfig,
    commands: Commands<'_>,
    disturbance: Disturbance<'_>,
) -> Result<Prediction, Sim2RealError> {
    let forces = disturbance.forces;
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
    // A delay shared by every dimension puts the simulation's clock that far behind the
    // frames: the anchor is the state at t − d, and commands are applied at their times.
    let common = common_delay(rt);
    let common_steps = (common / dt).round() as usize;
    let rate_of = rate_columns(&data.names);
    // Joints observed by position only: their velocity at an anchor is estimated from
    // the past positions (never from the frames the prediction is scored on).
    let estimated: Vec<(usize, usize)> = sim
        .position_dofs()
        .into_iter()
        .enumerate()
        .filter_map(|(k, d)| Some((k, d?)))
        .filter(|&(k, _)| rate_of[k].is_none())
        .collect();
    // The frame whose command is applied at simulator step s (from the episode's start);
    // before the recording, the first frame's (only burn-in frames, unscored, see it).
    let issued = |s: usize, a: usize| -> usize {
        (s.saturating_sub(delay_steps[a] + common_steps) / data.frame_skip).min(frames - 1)
    };
    let sensor_delay_steps: Vec<usize> = rt
        .sensor_delay_s
        .iter()
        .map(|d| ((d.max(0.0) - common).max(0.0) / dt).round() as usize)
        .collect();
    let max_lag = sensor_delay_steps.iter().copied().max().unwrap_or(0);
    let anchors = cfg.anchors(frames);
    // Anchors (and the past frames they are built from) come from `anchor_obs` when given.
    let src: &[Vec<f64>] = ep.anchor_obs.as_deref().unwrap_or(&ep.obs);
    let mut pred = vec![vec![0.0; nobs]; frames];
    let mut contact = vec![false; frames];
    let mut ctrl = vec![0.0; nu];
    let zero = vec![0.0; sim.nv()];
    // Closed loop: the policy's commands of the current segment, from its start frame on.
    let mut own: Vec<Vec<f64>> = Vec::with_capacity(cfg.horizon.max(cfg.burn_in));
    let lead_in = disturbance.lead_in.min(cfg.burn_in);
    let mut lead_rows: Vec<(usize, Vec<f64>)> = Vec::new();
    for (i, &anchor_frame) in anchors.iter().enumerate() {
        // The simulation of this segment starts `lead_in` frames before its anchor.
        let start = if anchor_frame == 0 {
            0
        } else {
            anchor_frame - lead_in
        };
        let anchor = corrected(src, start, rt, common, frame_s, &rate_of);
        if start == 0 {
            sim.start(
                ep.initial_qpos.as_deref(),
                ep.initial_qvel.as_deref(),
                &anchor,
            )?;
        } else {
            sim.anchor(&anchor, true);
            let n = (start + 1).min(VELOCITY_WINDOW);
            let w = slope_weights(n);
            let velocities: Vec<(usize, f64)> = estimated
                .iter()
                .map(|&(k, dof)| {
                    let v: f64 = (0..n)
                        .map(|j| {
                            w[j] * corrected(src, start + 1 + j - n, rt, common, frame_s, &rate_of)
                                [k]
                        })
                        .sum();
                    (dof, v / frame_s)
                })
                .collect();
            sim.set_velocities(&velocities);
        }
        // True values per simulator step, for delayed sensors: before the anchor, a ramp
        // from the reading (the value one delay ago) to the anchor's hypothesised value.
        let mut history: Vec<Vec<f64>> = (0..=max_lag)
            .map(|i| {
                let back = (max_lag - i) as f64 * dt;
                (0..nobs)
                    .map(|k| {
                        let own = own_delay(rt, k, common);
                        if own == 0.0 {
                            return anchor[k];
                        }
                        let reading = src[start][k] - rt.sensor_bias[k];
                        anchor[k] - back / own * (anchor[k] - reading)
                    })
                    .collect()
            })
            .collect();
        let reported = |history: &[Vec<f64>]| -> Vec<f64> {
            (0..nobs)
                .map(|k| {
                    let lag = sensor_delay_steps[k].min(history.len() - 1);
                    history[history.len() - 1 - lag][k] + rt.sensor_bias[k]
                })
                .collect()
        };
        // At the (simulation's) start the reported value is the observation itself.
        let end = anchors.get(i + 1).copied().unwrap_or(frames);
        let mut seg: Vec<Vec<f64>> = Vec::with_capacity(end - start);
        seg.push(src[start].clone());
        own.clear();
        for f in start..end - 1 {
            if let Commands::Policy(policy) = commands {
                let u = policy(&seg[f - start]);
                if u.len() != nu {
                    return Err(Sim2RealError::Config(format!(
                        "the policy gives {} commands; the scene has {nu} actuators",
                        u.len()
                    )));
                }
                own.push(u);
            }
            sim.set_applied(forces.and_then(|x| x.get(f)).unwrap_or(&zero));
            let mut touched = false;
            for sub in 0..data.frame_skip {
                let s = f * data.frame_skip + sub;
                for (a, c) in ctrl.iter_mut().enumerate() {
                    let i = issued(s, a);
                    let u = match own.get(i.wrapping_sub(start)) {
                        Some(row) if i >= start => row[a],
                        _ => ep.actions[i][a],
                    };
                    *c = deadzone(u, rt.deadzone[a]);
                }
                sim.step(&ctrl)?;
                touched |= sim.contacts() > 0;
                history.push(sim.read());
                if history.len() > max_lag + 1 {
                    history.remove(0);
                }
            }
            if f + 1 >= anchor_frame {
                contact[f + 1] |= touched;
            }
            seg.push(reported(&history));
        }
        for (j, row) in seg.into_iter().enumerate() {
            let f = start + j;
            if f < anchor_frame {
                lead_rows.push((f, row));
            } else {
                pred[f] = row;
            }
        }
    }
    let lead = if lead_in == 0 {
        Vec::new()
    } else {
        let mut lead = pred.clone();
        for (f, row) in lead_rows {
            lead[f] = row;
        }
        lead
    };
    Ok(Prediction {
        obs: pred,
        contact,
        lead,
    })
}
