//! Per-intention evaluation (thesis Sec. 6.6): the generator rolled out with each
//! intention of the latent's grid held fixed — the same reset seeds for every intention —
//! and each episode scored under every skill's reward, with the skill it achieved and the
//! path of its plot point (the final points are Fig. 6.3, the paths Fig. 6.4's heat maps).
//! The metrics are in `metrics`. It does not train.

use crate::ImitationError;
use crate::demos::Actor;
use crate::latent::LatentSpec;
use crate::tasks::SkillTask;
use closedloop_rl::Policy;
use serde::{Deserialize, Serialize};

/// One evaluated episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rollout {
    /// Its reset seed.
    pub seed: u64,
    /// Its undiscounted return under each skill's reward.
    pub skill_returns: Vec<f64>,
    /// The skill its last state achieved.
    pub achieved: Option<usize>,
    /// The plot point after reset and after every step.
    pub path: Vec<Vec<f64>>,
}

impl Rollout {
    /// The plot point at the end.
    pub fn last_point(&self) -> &[f64] {
        self.path.last().map_or(&[], Vec::as_slice)
    }
}

/// The episodes of one intention.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntentionRollouts {
    /// The intention held fixed.
    pub intention: Vec<f64>,
    /// Its episodes.
    pub rollouts: Vec<Rollout>,
}

impl IntentionRollouts {
    /// The mean return under each skill's reward.
    pub fn mean_returns(&self) -> Vec<f64> {
        mean_returns(&self.rollouts)
    }
}

/// The mean return under each skill's reward of `rollouts` (empty for none).
pub fn mean_returns(rollouts: &[Rollout]) -> Vec<f64> {
    let Some(first) = rollouts.first() else {
        return Vec::new();
    };
    let n = rollouts.len() as f64;
    (0..first.skill_returns.len())
        .map(|j| rollouts.iter().map(|r| r.skill_returns[j]).sum::<f64>() / n)
        .collect()
}

/// Of `rollouts` (of skill `skill`'s expert): the mean return under that skill's reward,
/// and the share of episodes that achieved it.
pub fn skill_score(rollouts: &[Rollout], skill: usize) -> (f64, f64) {
    let own = mean_returns(rollouts)
        .get(skill)
        .copied()
        .unwrap_or(f64::NAN);
    let hit = rollouts
        .iter()
        .filter(|r| r.achieved == Some(skill))
        .count();
    (own, hit as f64 / rollouts.len().max(1) as f64)
}

/// `episodes` episodes of `act` on `env` from reset seeds `first_seed, first_seed + 1, …`.
pub fn roll_out<E: SkillTask>(
    env: &mut E,
    act: &mut Actor<'_>,
    episodes: usize,
    first_seed: u64,
) -> Result<Vec<Rollout>, ImitationError> {
    let sim = |e: closedloop_core::CoreError| ImitationError::Config(e.to_string());
    (0..episodes as u64)
        .map(|e| {
            let seed = first_seed + e;
            let mut obs = env.reset(seed).map_err(sim)?;
            let mut returns = vec![0.0; env.skills()];
            let mut path = vec![env.point()];
            loop {
                let a = act(&obs)?;
                let step = env.step(&a).map_err(sim)?;
                for (r, v) in returns.iter_mut().zip(env.skill_rewards(&a)) {
                    *r += v;
                }
                path.push(env.point());
                obs = step.obs;
                if step.outcome.is_done() {
                    break;
                }
            }
            Ok(Rollout {
                seed,
                skill_returns: returns,
                achieved: env.achieved(),
                path,
            })
        })
        .collect()
}

/// The generator `policy` (input: the task's observation, then the intention) rolled out
/// with every intention of `latent`'s grid, `episodes` episodes each from the same seeds.
pub fn per_intention<E: SkillTask>(
    env: &mut E,
    policy: &Policy,
    latent: LatentSpec,
    episodes: usize,
    first_seed: u64,
) -> Result<Vec<IntentionRollouts>, ImitationError> {
    let want = env.spec().observation.dim() + latent.dim();
    if policy.obs_dim() != want {
        return Err(ImitationError::Mismatch(format!(
            "the generator takes {} inputs; the task's states and a {latent} intention are {want}",
            policy.obs_dim()
        )));
    }
    latent
        .grid()
        .into_iter()
        .map(|intention| {
            let mut act = |obs: &[f64]| -> Result<Vec<f64>, ImitationError> {
                let x: Vec<f64> = obs.iter().chain(&intention).copied().collect();
                Ok(policy.act(&x)?)
            };
            let rollouts = roll_out(env, &mut act, episodes, first_seed)?;
            Ok(IntentionRollouts {
                intention: intention.clone(),
                rollouts,
            })
        })
        .collect()
}
