//! What the SimOpt loop records and reports: one [`UpdateRecord`] per REPS update, one
//! [`IterationRecord`] per SimOpt iteration (serialised to `iterations.jsonl` by the CLI;
//! the episodes are written to their own files), and the [`Event`]s a progress display sees.

use crate::distribution::{ParamDistribution, UpdateInfo};
use crate::rollout::Episode;
use closedloop_rl::IterationStats;
use serde::{Deserialize, Serialize};

/// One REPS update of one SimOpt iteration.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct UpdateRecord {
    /// Mean discrepancy of the usable samples.
    pub mean_cost: f64,
    /// Lowest discrepancy.
    pub min_cost: f64,
    /// What REPS did.
    #[serde(flatten)]
    pub info: UpdateInfo,
    /// The distribution after the update.
    pub distribution: ParamDistribution,
}

/// What one SimOpt iteration did.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IterationRecord {
    /// 0-based iteration.
    pub iteration: usize,
    /// p_i, the distribution the policy was trained on.
    pub trained_on: ParamDistribution,
    /// Jitter added to p_i's covariance to make it positive definite (0: none needed).
    pub jitter: f64,
    /// PPO iterations run, and the last one's statistics.
    pub rl_iterations: usize,
    /// Last PPO iteration's mean return in simulation.
    pub sim_return: f64,
    /// Last PPO iteration's success rate in simulation.
    pub sim_success: f64,
    /// Success of the real rollouts (None when the reality cannot tell).
    pub real_success: Option<f64>,
    /// Mean return of the real rollouts (None when unknown).
    pub real_return: Option<f64>,
    /// The REPS updates, in order; the last one's distribution is p_{i+1}.
    pub updates: Vec<UpdateRecord>,
    /// Parameter draws the randomised envs had to redraw.
    pub redraws: usize,
    /// PPO episodes cut short because their parameter draw diverged mid-episode.
    #[serde(default)]
    pub diverged: usize,
    /// The real episodes the updates were fitted to (written separately by callers).
    #[serde(skip)]
    pub real: Vec<Episode>,
    /// The policy's simulated episodes at the updated distribution's mean, from the real
    /// episodes' starts (written separately by callers; empty if that simulation diverged).
    #[serde(skip)]
    pub sim_at_mean: Vec<Episode>,
}

/// What the loop reports while it runs.
pub enum Event<'a> {
    /// A PPO iteration finished (`index` of `total`).
    Rl {
        /// Index.
        index: usize,
        /// Of.
        total: usize,
        /// Its statistics.
        stats: &'a IterationStats,
    },
    /// A REPS update finished.
    Update {
        /// Index.
        index: usize,
        /// Of.
        total: usize,
        /// The record.
        record: &'a UpdateRecord,
    },
}
