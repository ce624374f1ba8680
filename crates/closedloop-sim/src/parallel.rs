//! Parallel rollouts over cores with rayon: each worker builds its own [`MujocoEnv`] (one
//! `MjData` each, the compiled model shared), and episode `i` is reset with the `i`-th
//! seed, so results are the same for any number of threads.

use crate::{MujocoEnv, Override, Scene, SimError};
use closedloop_core::{Policy, Rollout, Trajectory};
use rayon::prelude::*;

/// Runs one episode per seed on a pool of `threads` workers (0: all cores). `make_policy`
/// builds a policy for a worker; it receives the worker's env so that scripted policies can
/// read the full state.
pub fn rollouts<P, F>(
    scene: &Scene,
    overrides: &[Override],
    seeds: &[u64],
    threads: usize,
    make_policy: F,
) -> Result<Vec<Trajectory>, SimError>
where
    P: Policy,
    F: Fn() -> P + Sync,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SimError::InvalidValue {
            target: "threads".into(),
            reason: e.to_string(),
        })?;
    pool.install(|| {
        seeds
            .par_iter()
            .map_init(
                || MujocoEnv::new(scene, overrides).map(|e| (e, make_policy())),
                |state, &seed| match state {
                    Ok((env, policy)) => {
                        Rollout::run(env, policy, seed, None).map_err(SimError::from)
                    }
                    Err(e) => Err(SimError::InvalidValue {
                        target: "worker env".into(),
                        reason: e.to_string(),
                    }),
                },
            )
            .collect()
    })
}

/// Runs the task's scripted controller for one episode per seed, in parallel.
pub fn scripted_rollouts(
    scene: &Scene,
    overrides: &[Override],
    seeds: &[u64],
    threads: usize,
) -> Result<Vec<Trajectory>, SimError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SimError::InvalidValue {
            target: "threads".into(),
            reason: e.to_string(),
        })?;
    pool.install(|| {
        seeds
            .par_iter()
            .map_init(
                || MujocoEnv::new(scene, overrides),
                |env, &seed| match env {
                    Ok(env) => scripted_episode(env, seed),
                    Err(e) => Err(SimError::InvalidValue {
                        target: "worker env".into(),
                        reason: e.to_string(),
                    }),
                },
            )
            .collect()
    })
}

/// One episode of the task's scripted controller.
pub fn scripted_episode(env: &mut MujocoEnv, seed: u64) -> Result<Trajectory, SimError> {
    use closedloop_core::{Env, Outcome};
    let obs = env.reset(seed)?;
    let limit = env.spec().max_episode_steps;
    let mut t = Trajectory {
        seed,
        observations: vec![obs],
        actions: vec![],
        rewards: vec![],
        infos: vec![],
        outcome: Outcome::Running,
    };
    for _ in 0..limit {
        let mut a = env.scripted_action();
        env.spec().action.clip(&mut a);
        let s = env.step(&a)?;
        t.observations.push(s.obs);
        t.actions.push(a);
        t.rewards.push(s.reward);
        t.infos.push(s.info);
        t.outcome = s.outcome;
        if s.outcome.is_done() {
            break;
        }
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_do_not_depend_on_thread_count() {
        let scene = Scene::load("reacher_v1").expect("scene");
        let seeds: Vec<u64> = (0..6).collect();
        let one = scripted_rollouts(&scene, &[], &seeds, 1).expect("1 thread");
        let two = scripted_rollouts(&scene, &[], &seeds, 2).expect("2 threads");
        assert_eq!(one, two);
        let zero = rollouts(&scene, &[], &seeds[..2], 2, || {
            |_o: &[f64], _t: usize| vec![0.1, -0.1]
        })
        .expect("policy rollouts");
        assert_eq!(zero.len(), 2);
        assert_ne!(
            zero[0].observations, zero[1].observations,
            "different seeds differ"
        );
    }
}
