//! Learning tests: PPO on the MuJoCo point mass within a fixed budget.

use super::*;
use crate::eval::evaluate;
use closedloop_sim::{MujocoEnv, Scene};

fn envs(name: &str, n: usize) -> Vec<MujocoEnv> {
    let scene = Scene::load(name).expect("scene");
    (0..n)
        .map(|_| MujocoEnv::new(&scene, &[]).expect("env"))
        .collect()
}

fn mean_eval(ppo: &Ppo, envs: &mut [MujocoEnv]) -> f64 {
    let r = evaluate(&ppo.model(), ppo.normalizer(), envs, 16, 1_000).expect("eval");
    r.iter().map(|e| e.episode_return).sum::<f64>() / r.len() as f64
}

/// 25 iterations × 1600 steps: the deterministic policy's return must rise from the
/// untrained ≈ −37 to above −10 (measured: about −4 to −5 after 25 iterations).
#[test]
fn ppo_learns_point_mass_reaching() {
    let cfg = PpoConfig {
        agents: 8,
        steps_per_agent: 200,
        minibatch_per_agent: 50,
        seed: 3,
        ..PpoConfig::default()
    };
    let mut envs = envs("point_mass_v1", cfg.agents);
    let (obs, act) = {
        let s = closedloop_core::Env::spec(&envs[0]);
        (s.observation.dim(), s.action.dim())
    };
    let mut ppo = Ppo::new(cfg, obs, act, Backend::Flex).expect("ppo");
    let before = mean_eval(&ppo, &mut envs);
    for _ in 0..25 {
        let s = ppo.iteration(&mut envs).expect("iteration");
        assert!(s.update.approx_kl.is_finite() && s.update.epochs >= 1);
    }
    let after = mean_eval(&ppo, &mut envs);
    assert!(
        after > -10.0 && after > before + 15.0,
        "return {before} -> {after}"
    );
}

#[test]
fn same_seed_same_learning_curve() {
    let cfg = PpoConfig {
        agents: 2,
        steps_per_agent: 50,
        epochs: 2,
        minibatch_per_agent: 25,
        seed: 9,
        ..PpoConfig::default()
    };
    let run = || {
        let mut e = envs("point_mass_v1", 2);
        let mut p = Ppo::new(cfg.clone(), 6, 2, Backend::Flex).expect("ppo");
        (0..2)
            .map(|_| p.iteration(&mut e).expect("it").update.policy_loss)
            .collect::<Vec<f64>>()
    };
    assert_eq!(run(), run());
}

#[test]
fn mismatched_agent_count_is_an_error() {
    let mut e = envs("point_mass_v1", 3);
    let mut p = Ppo::new(PpoConfig::default(), 6, 2, Backend::Flex).expect("ppo");
    assert!(matches!(p.iteration(&mut e), Err(RlError::Config(_))));
}
