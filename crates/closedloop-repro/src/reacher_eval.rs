//! The reacher's test measure (Fig. 3.3 right): the final fingertip–target distance (the
//! task cost's headline distance, so any reacher observation works) of noise-free episodes
//! from fixed random test conditions, for any policy given as a closure from observation to
//! action; the log-spaced evaluation schedule of the model-free
//! baselines; and "episodes to reach a distance".

use crate::ReproError;
use closedloop_core::{Env, ResolvedCost};
use closedloop_sim::MujocoEnv;
use closedloop_traj::Condition;

/// A policy's mean action at an observation.
pub type Act<'a> = dyn FnMut(&[f64]) -> Result<Vec<f64>, ReproError> + 'a;

/// Mean final distance over fixed test conditions.
pub struct FinalDistance {
    tests: Vec<Condition>,
    horizon: usize,
    cost: ResolvedCost,
}

impl FinalDistance {
    /// For a task whose cost (bound to its observation) has a headline distance.
    pub fn new(
        cost: ResolvedCost,
        tests: Vec<Condition>,
        horizon: usize,
    ) -> Result<Self, ReproError> {
        if tests.is_empty() {
            return Err(ReproError::Usage("no test conditions".into()));
        }
        if cost.distance_name().is_none() {
            return Err(ReproError::Usage(
                "the task's cost has no distance term".into(),
            ));
        }
        Ok(Self {
            tests,
            horizon,
            cost,
        })
    }

    /// Runs `act` from every test condition for the horizon; the mean distance (m) between
    /// fingertip and target at the last step.
    pub fn measure(&mut self, env: &mut MujocoEnv, act: &mut Act<'_>) -> Result<f64, ReproError> {
        let mut total = 0.0;
        for c in &self.tests {
            let mut obs = c.reset(env)?;
            for _ in 0..self.horizon {
                let a = act(&obs)?;
                let step = env.step(&a).map_err(closedloop_traj::TrajError::from)?;
                let done = step.outcome.is_done();
                obs = step.obs;
                if done {
                    break;
                }
            }
            total += self.cost.distance(&obs).unwrap_or(f64::NAN);
        }
        Ok(total / self.tests.len() as f64)
    }
}

/// 1-based iterations at which to evaluate a run of `n` iterations: roughly 4 per decade,
/// always including the first and the last.
pub fn log_schedule(n: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut x = 1.0_f64;
    while (x.round() as usize) < n {
        let i = x.round() as usize;
        if out.last() != Some(&i) {
            out.push(i);
        }
        x *= 10f64.powf(0.25);
    }
    if n > 0 {
        out.push(n);
    }
    out
}

/// The first x at which `y` is at most `threshold` (None if never).
pub fn episodes_to_reach(x: &[f64], y: &[f64], threshold: f64) -> Option<f64> {
    x.iter()
        .zip(y)
        .find(|(_, v)| **v <= threshold)
        .map(|(e, _)| *e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_is_increasing_log_spaced_and_ends_at_n() {
        assert_eq!(log_schedule(1), vec![1]);
        assert_eq!(log_schedule(2), vec![1, 2]);
        let s = log_schedule(500);
        assert_eq!(s.first(), Some(&1));
        assert_eq!(s.last(), Some(&500));
        assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
        // About four points per decade over 2.7 decades.
        assert!((10..=14).contains(&s.len()), "{s:?}");
        assert!(log_schedule(0).is_empty());
    }

    #[test]
    fn episodes_to_reach_finds_the_first_crossing() {
        let x = [10.0, 20.0, 30.0];
        assert_eq!(episodes_to_reach(&x, &[0.3, 0.04, 0.01], 0.05), Some(20.0));
        assert_eq!(episodes_to_reach(&x, &[0.3, 0.2, 0.1], 0.05), None);
    }
}
