//! Scoring hypotheses against the recording, in parallel: the discrepancy of a hypothesis
//! on a set of episodes is the mean noise-normalised squared residual of its
//! multiple-shooting prediction ([`super::score`]); many hypotheses are scored at once with
//! rayon over (hypothesis, episode) pairs. A hypothesis under which the scene diverges is
//! discarded (no score) and counted.
//!
//! The *noise floor* — what a model that is right up to measurement noise would score — is
//! estimated by a parametric bootstrap: the observations are perturbed with fresh noise of
//! the estimated levels, the prediction from the perturbed anchors is compared with the
//! one from the recorded anchors (that spread is how anchor noise propagates over a
//! segment), and one is added for the noise on the compared frame itself.
//!
//! Both are means over shooting segments with the worst [`Evaluator::trim`] share (5 %)
//! of the segments left out: a rare segment where the prediction is chaotic even for the
//! true model (an impact that a noisy anchor shifts) must not outweigh the rest.

use super::hypothesis::{Hypothesis, realize};
use super::score::{add_noise, residuals, robust_variance};
use super::shoot::{Commands, Prediction, Runtime, ShootConfig, predict};
use crate::Sim2RealError;
use crate::recorded::{RealData, RealEpisode};
use closedloop_core::seed::rng_from_seed;
use closedloop_sim::{Override, Scene};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// (sum, count) of the finite entries of a residual table per shooting segment.
fn per_segment(r: &[Vec<f64>], shoot: ShootConfig) -> Vec<(f64, usize)> {
    let anchors = shoot.anchors(r.len());
    anchors
        .iter()
        .enumerate()
        .map(|(i, &a)| {
            let end = anchors.get(i + 1).copied().unwrap_or(r.len());
            r[a..end]
                .iter()
                .flatten()
                .filter(|v| !v.is_nan())
                .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1))
        })
        .filter(|(_, n)| *n > 0)
        .collect()
}

/// The mean residual over segments after dropping the `trim` share with the largest
/// segment means (at most that share, rounded down).
fn trimmed_mean(mut segs: Vec<(f64, usize)>, trim: f64) -> Option<f64> {
    if segs.is_empty() {
        return None;
    }
    segs.sort_by(|a, b| (a.0 / a.1 as f64).total_cmp(&(b.0 / b.1 as f64)));
    let drop = ((trim.clamp(0.0, 0.5)) * segs.len() as f64).floor() as usize;
    let kept = &segs[..segs.len() - drop];
    let (s, n) = kept
        .iter()
        .fold((0.0, 0usize), |(s, n), p| (s + p.0, n + p.1));
    (n > 0 && s.is_finite()).then(|| s / n as f64)
}

/// One episode's normalised squared residuals, `[frame][dimension]`.
pub type Table = Vec<Vec<f64>>;

/// A hypothesis in simulator terms.
pub type Realized = (Vec<Override>, Runtime);

/// Scores hypotheses on a recording.
pub struct Evaluator<'a> {
    /// The nominal scene.
    pub scene: &'a Scene,
    /// The recording.
    pub data: &'a RealData,
    /// Noise level per observed dimension.
    pub sigma: Vec<f64>,
    /// Multiple-shooting settings.
    pub shoot: ShootConfig,
    /// Where commands come from.
    pub commands: Commands<'a>,
    /// Share of the worst shooting segments left out of a discrepancy (see the module docs).
    pub trim: f64,
    diverged: AtomicUsize,
    evaluated: AtomicUsize,
}

impl<'a> Evaluator<'a> {
    /// An evaluator with the given noise levels and settings.
    pub fn new(
        scene: &'a Scene,
        data: &'a RealData,
        sigma: Vec<f64>,
        shoot: ShootConfig,
        commands: Commands<'a>,
    ) -> Self {
        Self {
            scene,
            data,
            sigma,
            shoot,
            commands,
            trim: 0.05,
            diverged: AtomicUsize::new(0),
            evaluated: AtomicUsize::new(0),
        }
    }

    /// (hypotheses discarded because the scene diverged, hypotheses scored).
    pub fn counts(&self) -> (usize, usize) {
        (
            self.diverged.load(Ordering::Relaxed),
            self.evaluated.load(Ordering::Relaxed),
        )
    }

    /// The simulator form of a hypothesis on this evaluator's scene and data.
    pub fn scene_hypothesis(&self, h: &Hypothesis<'_>) -> Realized {
        realize(self.scene, self.data.names.len(), h)
    }

    fn predict_episode(&self, h: &Realized, ep: &RealEpisode) -> Result<Prediction, Sim2RealError> {
        predict(
            self.scene,
            &h.0,
            &h.1,
            self.data,
            ep,
            self.shoot,
            self.commands,
        )
    }

    /// Per shooting segment of one episode: (sum, count) of its finite normalised squared
    /// residuals; `None` if the scene diverged.
    fn segments(&self, h: &Realized, ep: &RealEpisode) -> Option<Vec<(f64, usize)>> {
        let p = self.predict_episode(h, ep).ok()?;
        let r = residuals(&p.obs, &ep.obs, &self.sigma, self.shoot);
        let segs = per_segment(&r, self.shoot);
        segs.iter().all(|(s, _)| s.is_finite()).then_some(segs)
    }

    /// The discrepancy of each hypothesis on `episodes` (dataset episode positions); `None`
    /// where the scene diverged on any of them (counted).
    pub fn batch(&self, hyps: &[Realized], episodes: &[usize]) -> Vec<Option<f64>> {
        let jobs: Vec<(usize, usize)> = (0..hyps.len())
            .flat_map(|h| episodes.iter().map(move |&e| (h, e)))
            .collect();
        let parts: Vec<Option<Vec<(f64, usize)>>> = jobs
            .par_iter()
            .map(|&(h, e)| self.segments(&hyps[h], &self.data.episodes[e]))
            .collect();
        let mut out = Vec::with_capacity(hyps.len());
        for h in 0..hyps.len() {
            let chunk = &parts[h * episodes.len()..(h + 1) * episodes.len()];
            let segs: Option<Vec<(f64, usize)>> =
                chunk.iter().try_fold(Vec::new(), |mut acc, p| {
                    acc.extend(p.as_ref()?.iter().copied());
                    Some(acc)
                });
            let score = segs.and_then(|s| trimmed_mean(s, self.trim));
            if score.is_none() {
                self.diverged.fetch_add(1, Ordering::Relaxed);
            }
            out.push(score);
        }
        self.evaluated.fetch_add(hyps.len(), Ordering::Relaxed);
        out
    }

    /// Per shooting segment of `episodes` (in order): the segment's mean normalised
    /// squared residual, for paired comparisons of two hypotheses; `None` if the scene
    /// diverged.
    pub fn segment_means(&self, h: &Realized, episodes: &[usize]) -> Option<Vec<f64>> {
        let parts: Vec<Option<Vec<(f64, usize)>>> = episodes
            .par_iter()
            .map(|&e| self.segments(h, &self.data.episodes[e]))
            .collect();
        let mut out = Vec::new();
        for p in parts {
            out.extend(p?.into_iter().map(|(s, n)| s / n as f64));
        }
        Some(out)
    }

    /// Normalised squared residual tables (frame × dimension, anchors NaN) and per-frame
    /// contact flags of one hypothesis on `episodes`.
    pub fn tables(
        &self,
        h: &Realized,
        episodes: &[usize],
    ) -> Result<(Vec<Table>, Vec<Vec<bool>>), Sim2RealError> {
        let preds: Vec<Result<Prediction, Sim2RealError>> = episodes
            .par_iter()
            .map(|&e| self.predict_episode(h, &self.data.episodes[e]))
            .collect();
        let mut tables = Vec::new();
        let mut contact = Vec::new();
        for (p, &e) in preds.into_iter().zip(episodes) {
            let p = p?;
            let obs = &self.data.episodes[e].obs;
            tables.push(residuals(&p.obs, obs, &self.sigma, self.shoot));
            contact.push(p.contact);
        }
        Ok((tables, contact))
    }

    /// Per dimension: the measurement-noise level implied by hypothesis `h`'s one-frame
    /// predictions on `episodes`, never above `ceiling` (the model-free estimate). The
    /// one-frame error is the noise on the predicted frame plus the anchor's noise carried
    /// one frame on; the latter's share is measured by perturbing the anchors with the
    /// current estimate and subtracted, in four damped fixed-point steps. A wrong model
    /// only inflates the result.
    /// `None` if the scene diverged.
    pub fn one_step_sigma(
        &self,
        h: &Realized,
        episodes: &[usize],
        ceiling: &[f64],
    ) -> Option<Vec<f64>> {
        let cfg = ShootConfig {
            horizon: 2,
            burn_in: self.shoot.burn_in,
        };
        let n = self.data.names.len();
        let run = |ep: &RealEpisode| {
            predict(self.scene, &h.0, &h.1, self.data, ep, cfg, self.commands).ok()
        };
        let base: Vec<Option<Prediction>> = episodes
            .par_iter()
            .map(|&e| run(&self.data.episodes[e]))
            .collect();
        // Robust variance of the one-frame error per dimension.
        let mut err: Vec<Vec<f64>> = vec![Vec::new(); n];
        for (p, &e) in base.iter().zip(episodes) {
            let (p, obs) = (p.as_ref()?, &self.data.episodes[e].obs);
            for f in (0..obs.len()).filter(|&f| cfg.is_scored(f)) {
                for (k, v) in err.iter_mut().enumerate() {
                    v.push((p.obs[f][k] - obs[f][k]).abs());
                }
            }
        }
        let var1: Vec<f64> = err
            .into_iter()
            .map(|v| {
                if v.is_empty() {
                    f64::INFINITY
                } else {
                    robust_variance(v)
                }
            })
            .collect();
        let mut sigma: Vec<f64> = ceiling.to_vec();
        for round in 0..4u64 {
            let carried: Vec<Option<Vec<Vec<f64>>>> = episodes
                .par_iter()
                .zip(&base)
                .map(|(&e, b)| {
                    let ep = &self.data.episodes[e];
                    let mut rng = rng_from_seed(0x5EED ^ (round << 40) ^ e as u64);
                    let mut noisy = ep.clone();
                    add_noise(&mut noisy.obs, &sigma, &mut rng);
                    let (moved, b) = (run(&noisy)?, b.as_ref()?);
                    let frames = (0..ep.obs.len()).filter(|&f| cfg.is_scored(f));
                    Some(
                        frames
                            .map(|f| {
                                (0..n)
                                    .map(|k| (moved.obs[f][k] - b.obs[f][k]).abs())
                                    .collect::<Vec<f64>>()
                            })
                            .collect::<Vec<_>>(),
                    )
                })
                .collect();
            let carried: Vec<Vec<Vec<f64>>> = carried.into_iter().collect::<Option<_>>()?;
            sigma = (0..n)
                .map(|k| {
                    // The carried share by the same robust estimator as `var1`: under
                    // contact a perturbed anchor gives a few large errors whose mean
                    // square would exceed the typical one.
                    let c = robust_variance(carried.iter().flatten().map(|row| row[k]).collect());
                    // var1 = σ² + carried(σ): a damped fixed-point step (carried noise can
                    // come from other dimensions, e.g. a contact turning position noise
                    // into velocity).
                    let next = 0.5 * sigma[k].powi(2) + 0.5 * (var1[k] - c).max(0.05 * var1[k]);
                    next.sqrt().min(ceiling[k]).max(1e-12)
                })
                .collect();
        }
        Some(sigma)
    }

    /// The noise floor of hypothesis `h` on `episodes` (see the module docs), from
    /// `draws` bootstrap draws seeded by `seed`; `None` if the scene diverged.
    pub fn floor(&self, h: &Realized, episodes: &[usize], draws: usize, seed: u64) -> Option<f64> {
        let jobs: Vec<(usize, usize)> = (0..draws.max(1))
            .flat_map(|d| episodes.iter().map(move |&e| (d, e)))
            .collect();
        let spreads: Vec<Option<Vec<Vec<f64>>>> = jobs
            .par_iter()
            .map(|&(d, e)| {
                let ep = &self.data.episodes[e];
                let base = self.predict_episode(h, ep).ok()?;
                let mut rng = rng_from_seed(seed ^ ((d as u64) << 32) ^ e as u64);
                let mut noisy = ep.clone();
                add_noise(&mut noisy.obs, &self.sigma, &mut rng);
                let moved = self.predict_episode(h, &noisy).ok()?;
                Some(residuals(&moved.obs, &base.obs, &self.sigma, self.shoot))
            })
            .collect();
        let tables: Option<Vec<Vec<Vec<f64>>>> = spreads.into_iter().collect();
        let segs: Vec<(f64, usize)> = tables?
            .iter()
            .flat_map(|t| per_segment(t, self.shoot))
            // One more per compared entry: the noise on the compared frame itself.
            .map(|(s, n)| (s + n as f64, n))
            .collect();
        trimmed_mean(segs, self.trim)
    }
}
