//! The verdict's statistical test: a parametric bootstrap under the model being judged.
//!
//! H0: the recording is the model (nominal or corrected) plus the fitted noise
//! ([`super::noise_model`]: measurement noise per dimension, process noise per dof). Each
//! draw simulates a synthetic recording from H0 — every shooting segment from the
//! recorded anchor, the recorded (or policy) commands, fresh process noise, then fresh
//! measurement noise on every frame. Its anchors are read from the recording plus fresh
//! noise (an anchor built from past frames would otherwise straddle the seam between two
//! synthetic segments, which a real recording does not have). Where an anchor is built
//! from earlier frames — joints observed by position only, or a hypothesised sensor
//! delay — each segment is instead simulated from that window's start
//! ([`super::shoot::Disturbance::lead_in`]) so that the synthetic past readings, and the
//! state estimated from them, are consistent with the synthetic state. Each draw then
//! *re-fits* the model's effect magnitudes on the synthetic training episodes
//! (golden-section polish from the fitted values, as the diagnosis does) and scores the re-fitted model on the synthetic held-out episodes
//! exactly as the real ones are scored. The real held-out discrepancy is compared with
//! those draws: `z = (D − mean) / sd` with the spread inflated by √(1 + 1/B) for the
//! estimated moments, one-sided `p` from Student's t with `B − 1` degrees of freedom (the
//! predictive distribution of one more draw when mean and spread are estimated from `B`;
//! [`super::tails`]), and the empirical share of draws at or above `D`. Because the null
//! distribution comes from the fitted noise model rather than from a threshold tuned on
//! one generator, it carries over to other noise levels
//! and kinds (per-dimension levels, noise that enters the loop).
//!
//! It does not choose effects; [`super::diagnose`] does and calls this for the verdict.

use super::effects::{Candidate, Effect};
use super::evaluate::Evaluator;
use super::fit::polish;
use super::noise_model::NoiseModel;
use super::shoot::{Disturbance, predict_disturbed};
use super::tails::student_upper;
use super::velocity::{VELOCITY_WINDOW, position_only};
use crate::recorded::RealData;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use rayon::prelude::*;
use serde::Serialize;

/// The outcome of one test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TestResult {
    /// What was tested (`nominal` or the corrected model's effects).
    pub model: String,
    /// The real held-out discrepancy.
    pub statistic: f64,
    /// Mean of the bootstrap draws' held-out discrepancies.
    pub null_mean: f64,
    /// Their standard deviation.
    pub null_sd: f64,
    /// (statistic − mean) / (sd · √(1 + 1/draws)).
    pub z: f64,
    /// One-sided p-value: Student's t with `draws − 1` degrees of freedom at `z` (the
    /// predictive distribution of one more draw, [`super::tails`]).
    pub p_value: f64,
    /// Share of the draws at or above the statistic ((1 + count) / (1 + draws)).
    pub p_empirical: f64,
    /// Bootstrap draws.
    pub draws: usize,
    /// Whether the draws re-fitted the effect magnitudes.
    pub refit: bool,
}

impl TestResult {
    /// Whether H0 stands at level `alpha`.
    pub fn accepts(&self, alpha: f64) -> bool {
        self.p_value >= alpha
    }
}

/// Frames of simulated past each synthetic segment needs before its anchor: the anchor
/// is built from earlier frames where joints are observed by position only (the velocity
/// window) or a sensor delay is hypothesised (the readings one delay back, and one more
/// for the rate); 0 where the anchor is read off its own frame.
fn lead_in(terms: &[&Candidate], values: &[f64], data: &RealData) -> usize {
    let mut frames = if position_only(&data.names).is_empty() {
        0
    } else {
        VELOCITY_WINDOW - 1
    };
    for (c, v) in terms.iter().zip(values) {
        if c.effect == Effect::SensorDelay && *v > 0.0 {
            frames = frames.max((v * data.fps).ceil() as usize + 1);
        }
    }
    frames
}

/// One synthetic episode: its position, its frames and the frames its anchors read.
type Synthetic = (usize, Vec<Vec<f64>>, Vec<Vec<f64>>);

/// One synthetic recording of `episodes` under `terms` at `values` with `noise`; the
/// other episodes are copied. `None` if the scene diverged.
fn synthetic(
    ev: &Evaluator<'_>,
    terms: &[&Candidate],
    values: &[f64],
    noise: &NoiseModel,
    episodes: &[usize],
    seed: u64,
) -> Option<RealData> {
    let h: Vec<(&Candidate, f64)> = terms.iter().copied().zip(values.iter().copied()).collect();
    let (ov, rt) = ev.scene_hypothesis(&h);
    let data = ev.data;
    let lead_in = lead_in(terms, values, data);
    let made: Vec<Option<Synthetic>> = episodes
        .par_iter()
        .map(|&e| {
            let ep = &data.episodes[e];
            let mut rng = rng_from_seed(seed ^ (e as u64).wrapping_mul(0x9E37_79B9));
            let forces: Vec<Vec<f64>> = (0..ep.obs.len())
                .map(|_| {
                    noise
                        .process
                        .iter()
                        .map(|p| p * standard_normal(&mut rng))
                        .collect()
                })
                .collect();
            let truth = predict_disturbed(
                ev.scene,
                &ov,
                &rt,
                data,
                ep,
                ev.shoot,
                ev.commands,
                Disturbance {
                    forces: Some(&forces),
                    lead_in,
                },
            )
            .ok()?;
            let mut obs = truth.obs;
            let mut after_obs = rng.clone();
            noise.measure(&mut obs, &mut after_obs);
            let anchors = if lead_in > 0 {
                // Each segment's past simulated from `lead_in` frames before its anchor,
                // with the same measurement noise as the frames it shares with `obs`: the
                // anchor's estimated velocities then err as a real recording's do
                // (measurement noise, process noise and curvature within the window).
                let mut lead = truth.lead;
                noise.measure(&mut lead, &mut rng);
                lead
            } else {
                // Anchors from the real frames plus fresh noise: the synthetic world's
                // state at an anchor is the recorded one, and anchors built from past
                // frames then see the recording's continuity rather than the seams
                // between synthetic segments.
                let mut rows = ep.obs.clone();
                noise.measure(&mut rows, &mut after_obs);
                rows
            };
            Some((e, obs, anchors))
        })
        .collect();
    let mut out = data.clone();
    for m in made {
        let (e, obs, anchors) = m?;
        out.episodes[e].obs = obs;
        out.episodes[e].anchor_obs = Some(anchors);
    }
    Some(out)
}

/// Tests `terms` at `values` (none: the nominal model) on the real held-out discrepancy
/// `statistic`, with `draws` bootstrap draws under `noise`; the draws re-fit the values
/// on `train` with `polish_steps` golden-section evaluations per effect (0: no re-fit).
/// `None` if every draw diverged.
#[allow(clippy::too_many_arguments)]
pub fn test(
    ev: &Evaluator<'_>,
    terms: &[&Candidate],
    values: &[f64],
    statistic: f64,
    noise: &NoiseModel,
    train: &[usize],
    held: &[usize],
    draws: usize,
    polish_steps: usize,
    seed: u64,
) -> Option<TestResult> {
    let everyone: Vec<usize> = train.iter().chain(held).copied().collect();
    let refit = !terms.is_empty() && polish_steps > 0;
    let mut scores = Vec::with_capacity(draws);
    for d in 0..draws.max(2) {
        let seed_d = seed ^ ((d as u64 + 1) << 40);
        let Some(fake) = synthetic(ev, terms, values, noise, &everyone, seed_d) else {
            continue;
        };
        let ev_d = Evaluator::new(ev.scene, &fake, ev.sigma.clone(), ev.shoot, ev.commands);
        let vals = if refit {
            polish(&ev_d, terms, values, train, polish_steps).0
        } else {
            values.to_vec()
        };
        let h: Vec<(&Candidate, f64)> = terms.iter().copied().zip(vals).collect();
        if let Some(s) = ev_d.batch(&[ev_d.scene_hypothesis(&h)], held)[0] {
            scores.push(s);
        }
    }
    if scores.len() < 2 {
        return None;
    }
    let b = scores.len() as f64;
    let mean = scores.iter().sum::<f64>() / b;
    let sd = (scores.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (b - 1.0)).sqrt();
    let z = (statistic - mean) / (sd * (1.0 + 1.0 / b).sqrt()).max(1e-12 * mean.abs().max(1.0));
    let above = scores.iter().filter(|&&s| s >= statistic).count();
    let model = if terms.is_empty() {
        "nominal".to_string()
    } else {
        terms
            .iter()
            .zip(values)
            .map(|(c, v)| format!("{}:{}={v:.4}", c.effect.name(), c.target))
            .collect::<Vec<_>>()
            .join(" + ")
    };
    Some(TestResult {
        model,
        statistic,
        null_mean: mean,
        null_sd: sd,
        z,
        p_value: student_upper(z, b - 1.0),
        p_empirical: (1.0 + above as f64) / (1.0 + b),
        draws: scores.len(),
        refit,
    })
}
