//! Learning tests: PPO on the MuJoCo point mass within a fixed budget.

use super::*;
use crate::test_envs::{envs, mean_return};
use closedloop_sim::MujocoEnv;

fn mean_eval(ppo: &Ppo, envs: &mut [MujocoEnv]) -> f64 {
    mean_return(&ppo.model(), ppo.normalizer(), envs)
}

/// 25 iterations × 1600 steps: the deterministic policy's return must rise from the
/// untrained ≈ −37 to above −10 (measured: about −4 to −5 after 25 iterations).
/// A learner warm-started from another's inference model acts exactly like it and keeps
/// training (the SimOpt warm start, Sec. 7.4.3).
#[test]
fn warm_start_copies_the_policy_and_keeps_training() {
    let cfg = PpoConfig {
        agents: 2,
        steps_per_agent: 20,
        minibatch_per_agent: 10,
        seed: 1,
        ..PpoConfig::default()
    };
    let mut envs = envs("point_mass_v1", cfg.agents);
    let (obs, act) = {
        let s = closedloop_core::Env::spec(&envs[0]);
        (s.observation.dim(), s.action.dim())
    };
    let mut a = Ppo::new(cfg.clone(), obs, act, Backend::Flex).expect("ppo");
    a.iteration(&mut envs).expect("iteration");
    let mut b = Ppo::new(PpoConfig { seed: 9, ..cfg }, obs, act, Backend::Flex).expect("ppo");
    b.warm_start(&a.model(), a.normalizer().clone())
        .expect("warm start");
    assert_eq!(mean_eval(&a, &mut envs), mean_eval(&b, &mut envs));
    let s = b.iteration(&mut envs).expect("training after a warm start");
    assert!(s.update.approx_kl.is_finite());
    assert_eq!(
        b.normalizer(),
        a.normalizer(),
        "the warm normaliser stays frozen"
    );
}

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

/// A 1-D env whose reward turns NaN after `nan_after` steps (a unit-test stand-in for a
/// simulator that blew up).
struct NanEnv {
    spec: closedloop_core::EnvSpec,
    t: usize,
    nan_after: usize,
}

impl NanEnv {
    fn new(nan_after: usize) -> Self {
        let space = |n: &str| closedloop_core::BoxSpace::new(vec![-1.0], vec![1.0], vec![n.into()]);
        Self {
            spec: closedloop_core::EnvSpec {
                name: "nan".into(),
                observation: space("x"),
                action: space("u"),
                dt_s: 0.1,
                max_episode_steps: 10,
            },
            t: 0,
            nan_after,
        }
    }
}

impl closedloop_core::Env for NanEnv {
    fn spec(&self) -> &closedloop_core::EnvSpec {
        &self.spec
    }
    fn reset(&mut self, _seed: u64) -> Result<Vec<f64>, closedloop_core::CoreError> {
        Ok(vec![0.0])
    }
    fn step(&mut self, _a: &[f64]) -> Result<closedloop_core::Step, closedloop_core::CoreError> {
        self.t += 1;
        Ok(closedloop_core::Step {
            obs: vec![0.0],
            reward: if self.t > self.nan_after {
                f64::NAN
            } else {
                0.0
            },
            outcome: closedloop_core::Outcome::Running,
            info: Default::default(),
        })
    }
    fn get_state(&self) -> closedloop_core::EnvState {
        closedloop_core::EnvState {
            values: vec![],
            step_index: self.t,
        }
    }
    fn set_state(
        &mut self,
        _s: &closedloop_core::EnvState,
    ) -> Result<(), closedloop_core::CoreError> {
        Ok(())
    }
    fn observe(&self) -> Vec<f64> {
        vec![0.0]
    }
}

#[test]
fn a_nan_batch_stops_with_the_iteration_and_keeps_the_last_good_policy() {
    let cfg = PpoConfig {
        agents: 1,
        steps_per_agent: 20,
        minibatch_per_agent: 20,
        epochs: 2,
        ..PpoConfig::default()
    };
    let mut envs = vec![NanEnv::new(30)];
    let mut ppo = Ppo::new(cfg, 1, 1, Backend::Flex).expect("ppo");
    ppo.iteration(&mut envs).expect("first iteration is finite");
    let good = ppo.named_tensors().expect("tensors");
    match ppo.iteration(&mut envs) {
        Err(RlError::NonFinite { iteration, .. }) => assert_eq!(iteration, 1),
        other => panic!("expected NonFinite, got {:?}", other.map(|s| s.iteration)),
    }
    assert_eq!(ppo.named_tensors().expect("tensors"), good);
}

/// Reacher is far harder for PPO (thesis Fig. 3.3 right: it needs orders of magnitude more
/// samples than PILQR): 20 iterations × 2048 steps must lift the deterministic return from
/// ≈ −9.6 to above −8.3 (measured ≈ −7.2; the scripted IK controller scores −2.9).
#[test]
fn ppo_improves_reacher_within_40k_steps() {
    let cfg = PpoConfig {
        agents: 8,
        steps_per_agent: 256,
        seed: 2,
        ..PpoConfig::default()
    };
    let mut envs = envs("reacher_v1", cfg.agents);
    let dx = closedloop_core::Env::spec(&envs[0]).observation.dim();
    let mut ppo = Ppo::new(cfg, dx, 2, Backend::Flex).expect("ppo");
    let before = mean_eval(&ppo, &mut envs);
    for _ in 0..20 {
        ppo.iteration(&mut envs).expect("iteration");
    }
    let after = mean_eval(&ppo, &mut envs);
    assert!(
        after > -8.3 && after > before + 1.0,
        "return {before} -> {after}"
    );
}
