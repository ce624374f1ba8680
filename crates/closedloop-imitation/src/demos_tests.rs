//! Demonstrations end to end on the two-target reacher: recorded per skill, shuffled
//! without losing their provenance, written as a LeRobot dataset and read back, a dataset
//! of another task refused; per-intention evaluation scores each rollout under every
//! skill's reward.

use crate::ImitationError;
use crate::demo_io::{read_demos, write_demos};
use crate::demos::Demonstrations;
use crate::evaluate::per_intention;
use crate::latent::LatentSpec;
use crate::tasks::{MultiReacher, MultiReacherConfig, SkillTask};
use closedloop_core::Env;
use closedloop_nets::{Activation, Backend};
use closedloop_rl::{ActorCritic, ObsNormalizer, Policy};
use closedloop_sim::Scene;

fn reacher(scene: &Scene) -> MultiReacher {
    MultiReacher::new(scene, MultiReacherConfig::default()).expect("task")
}

/// Two "experts": constant torques of opposite sign.
fn demos(env: &mut MultiReacher) -> Demonstrations {
    let mut d = Demonstrations::default();
    for (skill, u) in [(0, 0.5), (1, -0.5)] {
        let mut act = |_: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(vec![u, u]) };
        let eps = d
            .record(env, &mut act, skill, 2, 10 * skill as u64, &[0.1, 0.1])
            .expect("record");
        assert_eq!(eps.len(), 2);
        assert!(eps.iter().all(|e| e.episode_return.is_finite()));
    }
    d
}

#[test]
fn demonstrations_shuffle_and_round_trip_through_lerobot() {
    let scene = Scene::load("reacher_v1").expect("scene");
    let mut env = reacher(&scene);
    let d = demos(&mut env);
    assert_eq!((d.len(), d.skills()), (200, 2));
    assert_eq!(d.episode[199], 3, "episodes numbered over the set");
    assert_eq!(d.step[49], 49);
    let s = d.shuffled(7);
    assert_ne!(s.skill, d.skill, "shuffled");
    // Provenance travels with its pair: skill 0's actions are positive (noise 0.1).
    assert!(
        (0..s.len()).all(|i| (s.pairs.actions[i][0] > 0.0) == (s.skill[i] == 0)),
        "a pair lost its skill"
    );
    assert_eq!(s.of_skill(1).len(), 100);
    let dir = tempfile::tempdir().expect("tmp");
    let root = dir.path().join("demos");
    write_demos(&root, env.spec(), &s, false).expect("write");
    let back = read_demos(&root, 14, 2).expect("read");
    assert_eq!(
        (back.skill.clone(), back.episode.clone()),
        (s.skill.clone(), s.episode.clone())
    );
    let err = |v: f64, w: f64| (v - w).abs() < 1e-6 * (1.0 + w.abs());
    assert!(
        back.pairs
            .obs
            .iter()
            .flatten()
            .zip(s.pairs.obs.iter().flatten())
            .all(|(a, b)| err(*a, *b)),
        "float32 storage"
    );
    // A task of other dimensions: both widths named.
    let e = read_demos(&root, 22, 2)
        .expect_err("4-target states")
        .to_string();
    assert!(e.contains("14 dimensions") && e.contains("22"), "{e}");
    let e = read_demos(&root, 14, 3).expect_err("3 actions").to_string();
    assert!(e.contains("action"), "{e}");
    assert!(
        write_demos(&root, env.spec(), &s, false).is_err(),
        "no silent overwrite"
    );
}

#[test]
fn per_intention_rollouts_share_seeds_and_score_every_skill() {
    let scene = Scene::load("reacher_v1").expect("scene");
    let mut env = reacher(&scene);
    let latent: LatentSpec = "categorical:2".parse().expect("latent");
    let device = Backend::Flex.device().expect("device");
    let policy = Policy {
        model: ActorCritic::new(16, 2, &[8], Activation::Tanh, -0.5, &device),
        normalizer: ObsNormalizer::new(16),
    };
    let out = per_intention(&mut env, &policy, latent, 3, 100).expect("evaluate");
    assert_eq!(out.len(), 2);
    for r in &out {
        assert_eq!(r.rollouts.len(), 3);
        let seeds: Vec<u64> = r.rollouts.iter().map(|e| e.seed).collect();
        assert_eq!(seeds, vec![100, 101, 102]);
        for e in &r.rollouts {
            assert_eq!((e.skill_returns.len(), e.path.len()), (2, 51));
            assert!(e.skill_returns.iter().all(|v| *v < 0.0));
        }
    }
    // The returns are those of the env's own skill rewards.
    let mut skill0 = MultiReacher::new(
        &scene,
        MultiReacherConfig {
            skill: Some(0),
            ..MultiReacherConfig::default()
        },
    )
    .expect("task");
    let mut x = skill0.reset(100).expect("reset");
    let mut total = 0.0;
    for _ in 0..50 {
        let a = policy
            .act(&x.iter().copied().chain([1.0, 0.0]).collect::<Vec<_>>())
            .expect("act");
        let step = skill0.step(&a).expect("step");
        total += step.reward;
        x = step.obs;
    }
    assert!((total - out[0].rollouts[0].skill_returns[0]).abs() < 1e-9);
    assert_eq!(skill0.achieved(), out[0].rollouts[0].achieved);
    // A generator of another input width is refused.
    let four: LatentSpec = "categorical:4".parse().expect("latent");
    let e = per_intention(&mut env, &policy, four, 1, 0)
        .expect_err("width")
        .to_string();
    assert!(e.contains("16 inputs") && e.contains("18"), "{e}");
}
