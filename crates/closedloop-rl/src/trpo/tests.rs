//! Learning test: TRPO on the MuJoCo point mass within a fixed budget.

use super::*;
use crate::eval::evaluate;
use closedloop_sim::{MujocoEnv, Scene};

#[test]
fn trpo_learns_point_mass_reaching() {
    let cfg = TrpoConfig {
        agents: 8,
        steps_per_agent: 200,
        seed: 4,
        ..TrpoConfig::default()
    };
    let scene = Scene::load("point_mass_v1").expect("scene");
    let mut envs: Vec<MujocoEnv> = (0..cfg.agents)
        .map(|_| MujocoEnv::new(&scene, &[]).expect("env"))
        .collect();
    let mut trpo = Trpo::new(cfg, 6, 2, Backend::Flex).expect("trpo");
    let eval = |t: &Trpo, envs: &mut [MujocoEnv]| {
        let r = evaluate(&t.model(), t.normalizer(), envs, 16, 1_000).expect("eval");
        r.iter().map(|e| e.episode_return).sum::<f64>() / r.len() as f64
    };
    let before = eval(&trpo, &mut envs);
    for _ in 0..25 {
        let s = trpo.iteration(&mut envs).expect("iteration");
        eprintln!(
            "{} ret {:.3} kl {:.4} frac {}",
            s.iteration, s.mean_return, s.step.kl, s.step.step_fraction
        );
        assert!(s.step.kl <= 1.5 * 0.01 + 1e-9);
    }
    let after = eval(&trpo, &mut envs);
    assert!(
        after > -10.0 && after > before + 15.0,
        "return {before} -> {after}"
    );
}

/// Reacher within the same budget as PPO's test: ≈ −9.6 → above −8.3 (measured ≈ −7.0).
#[test]
fn trpo_improves_reacher_within_40k_steps() {
    let cfg = TrpoConfig {
        agents: 8,
        steps_per_agent: 256,
        seed: 2,
        ..TrpoConfig::default()
    };
    let scene = Scene::load("reacher_v1").expect("scene");
    let mut envs: Vec<MujocoEnv> = (0..cfg.agents)
        .map(|_| MujocoEnv::new(&scene, &[]).expect("env"))
        .collect();
    let mut trpo = Trpo::new(cfg, 8, 2, Backend::Flex).expect("trpo");
    let eval = |t: &Trpo, envs: &mut [MujocoEnv]| {
        let r = evaluate(&t.model(), t.normalizer(), envs, 16, 1_000).expect("eval");
        r.iter().map(|e| e.episode_return).sum::<f64>() / r.len() as f64
    };
    let before = eval(&trpo, &mut envs);
    for _ in 0..20 {
        trpo.iteration(&mut envs).expect("iteration");
    }
    let after = eval(&trpo, &mut envs);
    assert!(
        after > -8.3 && after > before + 1.0,
        "return {before} -> {after}"
    );
}
