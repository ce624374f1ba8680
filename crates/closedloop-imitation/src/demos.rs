//! Demonstrations of several skills (thesis Sec. 6.6): each skill's expert rolled out from
//! seeded resets, pooled and shuffled into one set of state-action pairs that carries no
//! label the learner may use. The skill, the source episode and the step of every pair
//! are kept beside it for evaluation and plots only — [`Demonstrations::pairs`] is all
//! the discriminator is given. Files: `demo_io`.

use crate::ImitationError;
use crate::batch::Pairs;
use closedloop_core::Env;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use rand::seq::SliceRandom;

/// A policy as the recorders call it: observation in, action out.
pub type Actor<'a> = dyn FnMut(&[f64]) -> Result<Vec<f64>, ImitationError> + 'a;

/// Pooled demonstrations with their (evaluation-only) provenance.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Demonstrations {
    /// The state-action pairs.
    pub pairs: Pairs,
    /// The skill of each pair.
    pub skill: Vec<usize>,
    /// The episode (numbered over the whole set) each pair comes from.
    pub episode: Vec<usize>,
    /// The step within its episode.
    pub step: Vec<usize>,
}

/// One recorded episode's summary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemoEpisode {
    /// Its reset seed.
    pub seed: u64,
    /// The task's undiscounted return (the skill's reward).
    pub episode_return: f64,
    /// Whether the task's success predicate held at the end.
    pub success: bool,
}

impl Demonstrations {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.skill.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.skill.is_empty()
    }

    /// Number of distinct skills (the largest index + 1).
    pub fn skills(&self) -> usize {
        self.skill.iter().max().map_or(0, |m| m + 1)
    }

    /// Rolls `episodes` episodes of `act` (the expert of `skill`) out on `env` from reset
    /// seeds `first_seed, first_seed + 1, …`, adding Gaussian noise of standard deviation
    /// `action_std` (per action dimension; empty: none) to the executed action — the
    /// expert's own exploration noise makes the demonstrations samples of its stochastic
    /// policy, as GAIL assumes; appends the pairs (the executed actions) and returns each
    /// episode's summary.
    pub fn record<E: Env>(
        &mut self,
        env: &mut E,
        act: &mut Actor<'_>,
        skill: usize,
        episodes: usize,
        first_seed: u64,
        action_std: &[f64],
    ) -> Result<Vec<DemoEpisode>, ImitationError> {
        let sim = |e: closedloop_core::CoreError| ImitationError::Config(e.to_string());
        let mut noise = rng_from_seed(first_seed ^ 0xD3_0A15E);
        let mut out = Vec::with_capacity(episodes);
        let first_number = self.episode.iter().max().map_or(0, |m| m + 1);
        for e in 0..episodes {
            let seed = first_seed + e as u64;
            let number = first_number + e;
            let mut obs = env.reset(seed).map_err(sim)?;
            let (mut ret, mut success) = (0.0, false);
            for t in 0.. {
                let mut a = act(&obs)?;
                for (v, s) in a.iter_mut().zip(action_std) {
                    *v += s * standard_normal(&mut noise);
                }
                let step = env.step(&a).map_err(sim)?;
                self.pairs.obs.push(std::mem::replace(&mut obs, step.obs));
                self.pairs.actions.push(a);
                self.skill.push(skill);
                self.episode.push(number);
                self.step.push(t);
                ret += step.reward;
                success = step.info.success;
                if step.outcome.is_done() {
                    break;
                }
            }
            out.push(DemoEpisode {
                seed,
                episode_return: ret,
                success,
            });
        }
        Ok(out)
    }

    /// The same pairs in an order drawn from `seed` (provenance moved along).
    pub fn shuffled(&self, seed: u64) -> Self {
        let mut order: Vec<usize> = (0..self.len()).collect();
        order.shuffle(&mut rng_from_seed(seed));
        Self {
            pairs: Pairs {
                obs: order.iter().map(|&i| self.pairs.obs[i].clone()).collect(),
                actions: order
                    .iter()
                    .map(|&i| self.pairs.actions[i].clone())
                    .collect(),
            },
            skill: order.iter().map(|&i| self.skill[i]).collect(),
            episode: order.iter().map(|&i| self.episode[i]).collect(),
            step: order.iter().map(|&i| self.step[i]).collect(),
        }
    }

    /// The pairs of one skill (for a per-skill GAIL baseline or a check).
    pub fn of_skill(&self, skill: usize) -> Pairs {
        let keep: Vec<usize> = (0..self.len())
            .filter(|&i| self.skill[i] == skill)
            .collect();
        Pairs {
            obs: keep.iter().map(|&i| self.pairs.obs[i].clone()).collect(),
            actions: keep
                .iter()
                .map(|&i| self.pairs.actions[i].clone())
                .collect(),
        }
    }

    /// Refuses provenance columns of other lengths than the pairs.
    pub fn check(&self) -> Result<(), ImitationError> {
        let n = self.pairs.len();
        if self.pairs.actions.len() != n
            || self.skill.len() != n
            || self.episode.len() != n
            || self.step.len() != n
        {
            return Err(ImitationError::Mismatch(format!(
                "demonstrations: {n} states, {} actions, {} skills, {} episodes, {} steps",
                self.pairs.actions.len(),
                self.skill.len(),
                self.episode.len(),
                self.step.len()
            )));
        }
        Ok(())
    }
}
