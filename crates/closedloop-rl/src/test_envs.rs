//! What the learning tests of PPO and TRPO share: MuJoCo envs of a scene and the
//! deterministic policy's mean return on 16 fixed test resets.

use crate::agent::ActorCritic;
use crate::eval::evaluate;
use crate::normalizer::ObsNormalizer;
use closedloop_sim::{MujocoEnv, Scene};

/// `n` environments of the scene `name`.
pub fn envs(name: &str, n: usize) -> Vec<MujocoEnv> {
    let scene = Scene::load(name).expect("scene");
    (0..n)
        .map(|_| MujocoEnv::new(&scene, &[]).expect("env"))
        .collect()
}

/// Mean return of `model`'s mean action over 16 episodes from reset seeds 1000…1015.
pub fn mean_return(model: &ActorCritic, norm: &ObsNormalizer, envs: &mut [MujocoEnv]) -> f64 {
    let r = evaluate(model, norm, envs, 16, 1_000, None).expect("eval");
    r.iter().map(|e| e.episode_return).sum::<f64>() / r.len() as f64
}
