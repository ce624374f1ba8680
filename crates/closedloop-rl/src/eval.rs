//! Deterministic evaluation of a trained actor-critic: the policy's mean action on the
//! normalised observation, episodes from seeded resets, run in parallel over environments.
//! Each episode records its return, its success and, given the task's cost, the headline
//! distance of its final observation (fingertip–target, block–goal: the cost's first state
//! term, [`ResolvedCost::distance`]).

use crate::RlError;
use crate::agent::ActorCritic;
use crate::normalizer::ObsNormalizer;
use closedloop_core::{Env, ResolvedCost};
use closedloop_nets::convert::{matrix, rows};
use rayon::prelude::*;
use serde::Serialize;

/// The mean action of `model` at raw observation `obs`.
pub fn act(model: &ActorCritic, norm: &ObsNormalizer, obs: &[f64]) -> Result<Vec<f64>, RlError> {
    let device = model.policy.log_std.val().device();
    let x = matrix(&[norm.apply(obs)], obs.len(), &device)?;
    Ok(rows(model.policy.forward(x))?.remove(0))
}

/// One evaluated episode.
#[derive(Debug, Clone, Serialize)]
pub struct EpisodeResult {
    /// Reset seed.
    pub seed: u64,
    /// Undiscounted return.
    pub episode_return: f64,
    /// Steps.
    pub length: usize,
    /// Success predicate at the last step.
    pub success: bool,
    /// The cost's headline distance at the final observation (None without a cost or a
    /// state term).
    pub final_distance: Option<f64>,
}

/// Episodes, mean and (population) standard deviation of the return, and success rate of a
/// set of evaluated episodes (zeros for none).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EvalSummary {
    /// Episodes.
    pub episodes: usize,
    /// Mean undiscounted return.
    pub mean_return: f64,
    /// Standard deviation of the return.
    pub std_return: f64,
    /// Fraction of episodes whose success predicate held at the end.
    pub success_rate: f64,
    /// Mean final distance, when every episode has one.
    pub mean_final_distance: Option<f64>,
}

impl EvalSummary {
    /// Summarises `eps`.
    pub fn of(eps: &[EpisodeResult]) -> Self {
        let n = eps.len().max(1) as f64;
        let mean = eps.iter().map(|e| e.episode_return).sum::<f64>() / n;
        let var = eps
            .iter()
            .map(|e| (e.episode_return - mean).powi(2))
            .sum::<f64>()
            / n;
        Self {
            episodes: eps.len(),
            mean_return: mean,
            std_return: var.sqrt(),
            success_rate: eps.iter().filter(|e| e.success).count() as f64 / n,
            mean_final_distance: eps
                .iter()
                .map(|e| e.final_distance)
                .sum::<Option<f64>>()
                .filter(|_| !eps.is_empty())
                .map(|d| d / n),
        }
    }
}

/// Runs `episodes` deterministic episodes with reset seeds `seed, seed+1, …`, spread over
/// `envs` (the result does not depend on how many). `cost`, when given, is the task's cost
/// bound to its observation; it gives each episode's final distance.
pub fn evaluate<E: Env + Send>(
    model: &ActorCritic,
    norm: &ObsNormalizer,
    envs: &mut [E],
    episodes: usize,
    seed: u64,
    cost: Option<&ResolvedCost>,
) -> Result<Vec<EpisodeResult>, RlError> {
    if envs.is_empty() {
        return Err(RlError::Config(
            "evaluation needs at least one environment".into(),
        ));
    }
    let workers = envs.len().min(episodes.max(1));
    let per = episodes.div_ceil(workers);
    let blocks: Vec<Result<Vec<EpisodeResult>, RlError>> = envs[..workers]
        .par_iter_mut()
        .enumerate()
        .map(|(w, env)| {
            (w * per..((w + 1) * per).min(episodes))
                .map(|k| {
                    let s = seed + k as u64;
                    let mut obs = env.reset(s)?;
                    let (mut ret, mut len) = (0.0, 0);
                    loop {
                        let step = env.step(&act(model, norm, &obs)?)?;
                        ret += step.reward;
                        len += 1;
                        if step.outcome.is_done() {
                            return Ok(EpisodeResult {
                                seed: s,
                                episode_return: ret,
                                length: len,
                                success: step.info.success,
                                final_distance: cost.and_then(|c| c.distance(&step.obs)),
                            });
                        }
                        obs = step.obs;
                    }
                })
                .collect()
        })
        .collect();
    let mut out = Vec::with_capacity(episodes);
    for b in blocks {
        out.extend(b?);
    }
    Ok(out)
}
