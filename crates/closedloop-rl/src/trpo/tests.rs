//! Learning test: TRPO on the MuJoCo point mass within a fixed budget.

use super::*;
use crate::test_envs::{envs, mean_return};
use closedloop_sim::MujocoEnv;

fn mean_eval(trpo: &Trpo, envs: &mut [MujocoEnv]) -> f64 {
    mean_return(&trpo.model(), trpo.normalizer(), envs)
}

#[test]
fn trpo_learns_point_mass_reaching() {
    let cfg = TrpoConfig {
        agents: 8,
        steps_per_agent: 200,
        seed: 4,
        ..TrpoConfig::default()
    };
    let mut envs = envs("point_mass_v1", cfg.agents);
    let mut trpo = Trpo::new(cfg, 6, 2, Backend::Flex).expect("trpo");
    let before = mean_eval(&trpo, &mut envs);
    for _ in 0..25 {
        let s = trpo.iteration(&mut envs).expect("iteration");
        assert!(s.step.kl <= 1.5 * 0.01 + 1e-9);
    }
    let after = mean_eval(&trpo, &mut envs);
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
    let mut envs = envs("reacher_v1", cfg.agents);
    let dx = closedloop_core::Env::spec(&envs[0]).observation.dim();
    let mut trpo = Trpo::new(cfg, dx, 2, Backend::Flex).expect("trpo");
    let before = mean_eval(&trpo, &mut envs);
    for _ in 0..20 {
        trpo.iteration(&mut envs).expect("iteration");
    }
    let after = mean_eval(&trpo, &mut envs);
    assert!(
        after > -8.3 && after > before + 1.0,
        "return {before} -> {after}"
    );
}
