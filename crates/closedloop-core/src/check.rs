//! `check_env`: the conformance test every environment's test suite calls.
//!
//! It checks the contract of [`crate::Env`]: spaces are consistent, `reset(seed)` is
//! deterministic and inside the observation space's shape, observations and rewards are
//! finite, reward terms sum to the reward, wrong-length and non-finite actions are errors,
//! out-of-bound actions are clipped rather than rejected, `get_state`/`set_state` reproduces
//! the next step exactly, and episodes are truncated at `max_episode_steps`.

use crate::{Env, Outcome, seed::rng_from_seed};

/// A violated clause of the env contract.
#[derive(Debug, thiserror::Error)]
#[error("check_env({env}): {clause}")]
pub struct CheckEnvError {
    /// Name of the environment.
    pub env: String,
    /// What failed.
    pub clause: String,
}

/// Runs the contract checks on `env`, returning the first violation.
pub fn check_env<E: Env + ?Sized>(env: &mut E) -> Result<(), CheckEnvError> {
    let spec = env.spec().clone();
    let fail = |clause: String| CheckEnvError {
        env: spec.name.clone(),
        clause,
    };
    let (n_obs, n_act) = (spec.observation.dim(), spec.action.dim());
    if n_act == 0 {
        return Err(fail("action space is empty".into()));
    }
    if !(spec.dt_s.is_finite() && spec.dt_s > 0.0) {
        return Err(fail(format!("dt_s must be positive, is {}", spec.dt_s)));
    }
    if spec.max_episode_steps == 0 {
        return Err(fail("max_episode_steps is 0".into()));
    }
    let err = |what: &str, e: crate::CoreError| fail(format!("{what} failed: {e}"));

    // reset determinism
    let o1 = env.reset(11).map_err(|e| err("reset(11)", e))?;
    let o2 = env.reset(11).map_err(|e| err("reset(11) again", e))?;
    if o1 != o2 {
        return Err(fail(
            "reset with the same seed gave different observations".into(),
        ));
    }
    if o1.len() != n_obs {
        return Err(fail(format!(
            "observation has {} values, space has {n_obs}",
            o1.len()
        )));
    }
    if o1.iter().any(|v| !v.is_finite()) {
        return Err(fail("initial observation is not finite".into()));
    }
    if env.observe() != o1 {
        return Err(fail(
            "observe() after reset differs from reset's observation".into(),
        ));
    }

    // bad actions are errors, not panics
    if env.step(&vec![0.0; n_act + 1]).is_ok() {
        return Err(fail("a too-long action was accepted".into()));
    }
    let mut nan = vec![0.0; n_act];
    nan[0] = f64::NAN;
    if env.step(&nan).is_ok() {
        return Err(fail("a NaN action was accepted".into()));
    }

    // state round trip reproduces the next step
    let mut rng = rng_from_seed(5);
    let random_action = |rng: &mut crate::seed::Rng| spec.action.sample(rng);
    env.reset(3).map_err(|e| err("reset(3)", e))?;
    for _ in 0..3 {
        let a = random_action(&mut rng);
        env.step(&a).map_err(|e| err("step", e))?;
    }
    let saved = env.get_state();
    let a = random_action(&mut rng);
    let first = env.step(&a).map_err(|e| err("step after get_state", e))?;
    env.set_state(&saved).map_err(|e| err("set_state", e))?;
    let again = env.step(&a).map_err(|e| err("step after set_state", e))?;
    if first.obs != again.obs || first.reward != again.reward {
        return Err(fail(
            "set_state(get_state()) did not reproduce the next step".into(),
        ));
    }

    // clipping: a far out-of-bounds action behaves like its clipped value
    if spec.action.is_bounded() {
        let far: Vec<f64> = spec
            .action
            .high
            .iter()
            .map(|h| h + 10.0 * (1.0 + h.abs()))
            .collect();
        env.set_state(&saved).map_err(|e| err("set_state", e))?;
        let s_far = env
            .step(&far)
            .map_err(|e| err("step with out-of-bounds action", e))?;
        env.set_state(&saved).map_err(|e| err("set_state", e))?;
        let s_hi = env
            .step(&spec.action.high)
            .map_err(|e| err("step at the upper bound", e))?;
        if s_far.obs != s_hi.obs {
            return Err(fail(
                "out-of-bounds action was not clipped to the action space".into(),
            ));
        }
    }

    // full episode: finite values, reward terms add up, truncation at the limit
    env.reset(4).map_err(|e| err("reset(4)", e))?;
    let mut last = Outcome::Running;
    let mut steps = 0;
    while !last.is_done() && steps <= spec.max_episode_steps {
        let s = env
            .step(&random_action(&mut rng))
            .map_err(|e| err("step", e))?;
        steps += 1;
        if s.obs.len() != n_obs || s.obs.iter().any(|v| !v.is_finite()) {
            return Err(fail(format!(
                "observation at step {steps} is malformed or not finite"
            )));
        }
        if !s.reward.is_finite() {
            return Err(fail(format!("reward at step {steps} is not finite")));
        }
        let sum: f64 = s.info.reward_terms.iter().map(|(_, v)| v).sum();
        if !s.info.reward_terms.is_empty() && (sum - s.reward).abs() > 1e-9 * (1.0 + s.reward.abs())
        {
            return Err(fail(format!(
                "reward terms sum to {sum}, reward is {}",
                s.reward
            )));
        }
        last = s.outcome;
    }
    if last == Outcome::Truncated && steps != spec.max_episode_steps {
        return Err(fail(format!(
            "truncated after {steps} steps, limit is {}",
            spec.max_episode_steps
        )));
    }
    if !last.is_done() {
        return Err(fail("episode ran past max_episode_steps".into()));
    }
    if env.step(&vec![0.0; n_act]).is_ok() {
        return Err(fail("step after the episode ended was accepted".into()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::validate_action;
    use crate::{BoxSpace, CoreError, EnvSpec, EnvState, Step, StepInfo};

    /// A 1-D double integrator, the smallest env that satisfies the contract.
    struct Integrator {
        spec: EnvSpec,
        x: [f64; 2],
        t: usize,
        done: bool,
        reset_noise: bool,
        calls: u64,
    }

    impl Integrator {
        fn new(reset_noise: bool) -> Self {
            let spec = EnvSpec {
                name: "integrator".into(),
                observation: BoxSpace::unbounded(vec!["qpos:x".into(), "qvel:x".into()]),
                action: BoxSpace::new(vec![-1.0], vec![1.0], vec!["ctrl:x".into()]),
                dt_s: 0.1,
                max_episode_steps: 20,
            };
            Self {
                spec,
                x: [0.0; 2],
                t: 0,
                done: true,
                reset_noise,
                calls: 0,
            }
        }
    }

    impl Env for Integrator {
        fn spec(&self) -> &EnvSpec {
            &self.spec
        }
        fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
            self.calls += 1;
            let jitter = if self.reset_noise {
                self.calls as f64
            } else {
                0.0
            };
            self.x = [(seed % 7) as f64 * 0.1 + jitter, 0.0];
            self.t = 0;
            self.done = false;
            Ok(self.observe())
        }
        fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
            validate_action(&self.spec.action, action)?;
            if self.done {
                return Err(CoreError::NotRunning("over"));
            }
            let u = action[0].clamp(-1.0, 1.0);
            self.x[1] += u * self.spec.dt_s;
            self.x[0] += self.x[1] * self.spec.dt_s;
            self.t += 1;
            let outcome = if self.t >= self.spec.max_episode_steps {
                Outcome::Truncated
            } else {
                Outcome::Running
            };
            self.done = outcome.is_done();
            let r = -self.x[0].abs();
            Ok(Step {
                obs: self.observe(),
                reward: r,
                outcome,
                info: StepInfo {
                    reward_terms: vec![("distance".into(), r)],
                    success: false,
                },
            })
        }
        fn get_state(&self) -> EnvState {
            EnvState {
                values: self.x.to_vec(),
                step_index: self.t,
            }
        }
        fn set_state(&mut self, s: &EnvState) -> Result<(), CoreError> {
            if s.values.len() != 2 {
                return Err(CoreError::StateDim {
                    expected: 2,
                    got: s.values.len(),
                });
            }
            self.x = [s.values[0], s.values[1]];
            self.t = s.step_index;
            self.done = false;
            Ok(())
        }
        fn observe(&self) -> Vec<f64> {
            self.x.to_vec()
        }
    }

    #[test]
    fn conforming_env_passes() {
        check_env(&mut Integrator::new(false)).expect("integrator conforms");
    }

    #[test]
    fn nondeterministic_reset_is_caught() {
        let e = check_env(&mut Integrator::new(true)).expect_err("must fail");
        assert!(e.clause.contains("same seed"), "{e}");
    }
}
