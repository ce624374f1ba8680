//! Evaluation of a controller or global policy: noise-free rollouts (ε = 0, i.e. the mean
//! action) from given conditions, with total cost, the task's headline distance at the
//! final state and the env's success flag after the last step.

use crate::samples::{NoisyPolicy, over_envs};
use crate::{Condition, TrajError};
use closedloop_core::{Env, ResolvedCost};
use serde::{Deserialize, Serialize};

/// One evaluation episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Total cost (minus the total reward).
    pub cost: f64,
    /// [`ResolvedCost::distance`] at the final state (NaN if the cost has no state term).
    pub final_distance: f64,
    /// The env's success predicate after the last step.
    pub success: bool,
}

/// Summary over episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalSummary {
    /// Episodes run.
    pub episodes: usize,
    /// Mean total cost.
    pub mean_cost: f64,
    /// Mean final distance.
    pub mean_final_distance: f64,
    /// Fraction of successful episodes.
    pub success_rate: f64,
}

impl EvalSummary {
    /// Summarises `eps`.
    pub fn of(eps: &[Episode]) -> Self {
        let n = eps.len().max(1) as f64;
        Self {
            episodes: eps.len(),
            mean_cost: eps.iter().map(|e| e.cost).sum::<f64>() / n,
            mean_final_distance: eps.iter().map(|e| e.final_distance).sum::<f64>() / n,
            success_rate: eps.iter().filter(|e| e.success).count() as f64 / n,
        }
    }
}

/// Runs `policies[m]`'s mean actions from `conditions[m]` for every m, spread over `envs`.
pub fn evaluate<E: Env + Send>(
    envs: &mut [E],
    policies: &[&dyn NoisyPolicy],
    conditions: &[Condition],
    horizon: usize,
    cost: &ResolvedCost,
) -> Result<Vec<Episode>, TrajError> {
    if envs.is_empty() {
        return Err(TrajError::Config("no environments to evaluate with".into()));
    }
    if policies.len() != conditions.len() {
        return Err(TrajError::Shape(format!(
            "{} policies for {} conditions",
            policies.len(),
            conditions.len()
        )));
    }
    over_envs(envs, conditions.len(), |env, m| {
        episode(env, policies[m], &conditions[m], horizon, cost)
    })
}

fn episode<E: Env>(
    env: &mut E,
    policy: &dyn NoisyPolicy,
    cond: &Condition,
    horizon: usize,
    cost: &ResolvedCost,
) -> Result<Episode, TrajError> {
    let mut obs = cond.reset(env)?;
    let zeros = vec![0.0; policy.du()];
    let (mut total, mut success) = (0.0, false);
    for t in 0..horizon {
        let u = policy.act(t, &obs, &zeros);
        let step = env.step(&u)?;
        total -= step.reward;
        success = step.info.success;
        obs = step.obs;
        if step.outcome.is_done() {
            break;
        }
    }
    Ok(Episode {
        cost: total,
        final_distance: cost.distance(&obs).unwrap_or(f64::NAN),
        success,
    })
}
