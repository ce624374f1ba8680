//! Crate-level tests on `drawer_v1` with a fixed policy: simulated rollouts reproduce the
//! reality exactly at its true parameters, REPS recovers a hidden cabinet offset from the
//! handle observations, and a blown-up sample is discarded and counted.

use crate::policy::{BatchPolicy, ConstantPolicy};
use crate::presets::{drawer_cabinet_x, drawer_observed};
use crate::reality::{Reality, SceneReality};
use crate::rollout::RolloutMode;
use crate::simopt::{SimOpt, SimOptConfig};
use crate::{ParamDistribution, ParamSpace, ParamSpec, Scale};
use closedloop_sim::overrides::Param;
use closedloop_sim::{Override, Scene};

fn hidden(x: f64) -> Vec<Override> {
    vec![
        format!("body.pos:cabinet={x},0.85,0")
            .parse()
            .expect("override"),
    ]
}

/// A policy that reacts to what it sees: joint 1's velocity follows the handle's lateral
/// offset, so the arm's joint trajectory depends on where the cabinet is.
struct Follow;

impl BatchPolicy for Follow {
    fn act(&mut self, obs: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, crate::Sim2RealError> {
        // Observation 22 is site:handle:x (drawer_v1's 25-dimensional observation).
        Ok(obs
            .iter()
            .map(|o| {
                let mut a = vec![0.0; 8];
                a[0] = -2.0 * o[22];
                a[3] = -0.3;
                a
            })
            .collect())
    }
}

fn simopt(mode: RolloutMode, observed: Vec<(String, f64)>, std: f64) -> (SimOpt, Scene) {
    let scene = Scene::load("drawer_v1").expect("scene");
    let space = ParamSpace::new(drawer_cabinet_x(), &scene).expect("space");
    let cfg = SimOptConfig {
        updates_per_iteration: 8,
        samples_per_update: 60,
        real_episodes: 2,
        observed,
        mode,
        ..Default::default()
    };
    let init = ParamDistribution::diagonal(&[0.0], &[std]).expect("dist");
    (
        SimOpt::new(cfg, scene.clone(), space, Vec::new(), init).expect("simopt"),
        scene,
    )
}

#[test]
fn true_parameters_reproduce_the_reality_in_closed_and_open_loop() {
    for mode in [RolloutMode::ClosedLoop, RolloutMode::OpenLoop] {
        let (opt, scene) = simopt(mode, drawer_observed(true), 0.05);
        let mut real = SceneReality::new(scene, hidden(0.12)).expect("reality");
        let names: Vec<String> = drawer_observed(true).into_iter().map(|(n, _)| n).collect();
        let eps = real.rollouts(&mut Follow, &names, 2, 5).expect("real");
        assert_eq!(eps.len(), 2);
        assert_eq!(eps[0].observations.len(), 101);
        let c = opt
            .costs(&[vec![0.12], vec![0.0], vec![0.3]], &eps, &mut Follow)
            .expect("costs");
        assert!(c[0] < 1e-9, "{mode:?}: {c:?}");
        assert!(c[1] > 1.0 && c[2] > c[1], "{mode:?}: {c:?}");
    }
}

#[test]
fn closed_loop_rollouts_see_a_hidden_dimension_through_the_joints() {
    // Handle x hidden from D: only the joint angles are compared. Replaying the real
    // actions makes every sample's joints identical (nothing to learn from), while the
    // closed-loop policy's joints depend on where the cabinet is (Sec. 7.4.5).
    let names: Vec<String> = drawer_observed(false).into_iter().map(|(n, _)| n).collect();
    let mut spreads = Vec::new();
    for mode in [RolloutMode::ClosedLoop, RolloutMode::OpenLoop] {
        let (opt, scene) = simopt(mode, drawer_observed(false), 0.05);
        let mut real = SceneReality::new(scene, hidden(0.12)).expect("reality");
        let eps = real.rollouts(&mut Follow, &names, 1, 5).expect("real");
        let c = opt
            .costs(&[vec![0.12], vec![0.0]], &eps, &mut Follow)
            .expect("costs");
        spreads.push(c[1] - c[0]);
    }
    assert!(spreads[0] > 0.1, "closed loop: {spreads:?}");
    assert!(spreads[1].abs() < 1e-9, "open loop: {spreads:?}");
}

#[test]
fn reps_recovers_a_hidden_cabinet_offset() {
    let (mut opt, scene) = simopt(RolloutMode::ClosedLoop, drawer_observed(true), 0.05);
    let mut real = SceneReality::new(scene, hidden(0.15)).expect("reality");
    let names: Vec<String> = drawer_observed(true).into_iter().map(|(n, _)| n).collect();
    let eps = real.rollouts(&mut Follow, &names, 2, 0).expect("real");
    let records = opt.fit(&eps, &mut Follow, 1, &mut |_| {}).expect("fit");
    let mean = opt.distribution().mean[0];
    assert!((mean - 0.15).abs() < 0.02, "mean {mean}");
    assert!(
        records
            .iter()
            .all(|r| r.info.kl.is_finite() && r.info.discarded == 0)
    );
    assert!(records.last().expect("record").mean_cost < records[0].mean_cost);
}

/// Joint 4's spring stiffness on a log10 scale up to 1e10 N·m/rad — far enough to blow the
/// simulation up.
fn joint4_stiffness(scene: &Scene) -> ParamSpace {
    let stiffness = ParamSpec {
        name: "joint4_stiffness".into(),
        param: Param::JointStiffness,
        object: "joint4".into(),
        component: 0,
        scale: Scale::Log10,
        unit: "log10 N·m/rad".into(),
        range: [-3.0, 10.0],
    };
    ParamSpace::new(vec![stiffness], scene).expect("space")
}

#[test]
fn a_sample_that_blows_up_the_simulation_is_discarded_and_counted() {
    let scene = Scene::load("drawer_v1").expect("scene");
    let space = joint4_stiffness(&scene);
    let cfg = SimOptConfig {
        updates_per_iteration: 1,
        samples_per_update: 4,
        real_episodes: 1,
        observed: drawer_observed(true),
        ..Default::default()
    };
    let init = ParamDistribution::diagonal(&[0.0], &[0.1]).expect("dist");
    let opt = SimOpt::new(cfg, scene.clone(), space, Vec::new(), init).expect("simopt");
    let mut real = SceneReality::new(scene, Vec::new()).expect("reality");
    let names: Vec<String> = drawer_observed(true).into_iter().map(|(n, _)| n).collect();
    let mut still = ConstantPolicy(vec![0.0; 8]);
    let eps = real.rollouts(&mut still, &names, 1, 0).expect("real");
    let c = opt
        .costs(&[vec![0.0], vec![9.0], vec![-1.0]], &eps, &mut still)
        .expect("costs");
    assert!(c[0].is_finite() && c[2].is_finite(), "{c:?}");
    assert!(
        c[1].is_nan(),
        "the 1e9 N·m/rad sample must be flagged: {c:?}"
    );
    let mut d = ParamDistribution::diagonal(&[0.0], &[0.1]).expect("dist");
    let info = d
        .reps_update(&[vec![0.0], vec![9.0], vec![-1.0]], &c, &Default::default())
        .expect("update");
    assert_eq!((info.used, info.discarded), (2, 1));
    assert!(d.mean[0].is_finite() && d.mean[0] < 0.5);
}

#[test]
fn a_draw_that_diverges_mid_episode_truncates_it_and_is_counted() {
    use closedloop_core::{Env, Outcome};
    let scene = Scene::load("drawer_v1").expect("scene");
    let space = joint4_stiffness(&scene);
    let source = std::sync::Arc::new(crate::Randomization {
        scene,
        space,
        distribution: ParamDistribution::diagonal(&[9.0], &[1e-3]).expect("dist"),
        fixed: Vec::new(),
    });
    let mut env = crate::RandomizedEnv::new(source).expect("env");
    let first = env.reset(0).expect("the reset itself does not step");
    let step = env.step(&[0.0; 8]).expect("a truncation, not an error");
    assert_eq!(step.outcome, Outcome::Truncated);
    assert_eq!(step.obs, first, "the last finite observation");
    assert_eq!((step.reward, env.diverged()), (0.0, 1));
    env.reset(1).expect("a fresh draw after the blow-up");
}

#[test]
fn ppo_warm_starts_on_the_randomised_scene() {
    let scene = Scene::load("drawer_v1").expect("scene");
    let space = ParamSpace::new(drawer_cabinet_x(), &scene).expect("space");
    let source = std::sync::Arc::new(crate::Randomization {
        scene,
        space,
        distribution: ParamDistribution::diagonal(&[0.0], &[0.05]).expect("dist"),
        fixed: Vec::new(),
    });
    let cfg = closedloop_rl::PpoConfig {
        agents: 4,
        steps_per_agent: 100,
        ..closedloop_rl::PpoConfig::drawer()
    };
    let mut first = crate::train_randomized(source.clone(), cfg.clone(), None, 1, &mut |_, _| {})
        .expect("first");
    let obs = vec![vec![0.0; 25]; 3];
    first.policy.act(&obs).expect("act");
    closedloop_nets::named_tensors(&first.policy.model).expect("named");
    let second =
        crate::train_randomized(source, cfg, Some(&first.policy), 1, &mut |_, _| {}).expect("warm");
    assert!(second.stats[0].update.approx_kl.is_finite());
}

/// Diagnostic (run with --ignored --nocapture): PPO returns after a warm start on a shifted
/// cabinet.
#[test]
#[ignore]
fn diagnose_warm_start_on_a_shifted_cabinet() {
    let scene = Scene::load("drawer_v1").expect("scene");
    let space = ParamSpace::new(drawer_cabinet_x(), &scene).expect("space");
    let src = |x: f64, s: f64| {
        std::sync::Arc::new(crate::Randomization {
            scene: scene.clone(),
            space: space.clone(),
            distribution: ParamDistribution::diagonal(&[x], &[s]).expect("dist"),
            fixed: Vec::new(),
        })
    };
    let cfg = closedloop_rl::PpoConfig {
        agents: 32,
        steps_per_agent: 100,
        ..closedloop_rl::PpoConfig::drawer()
    };
    let first = crate::train_randomized(src(0.0, 0.02), cfg.clone(), None, 100, &mut |i, s| {
        if i % 10 == 9 {
            eprintln!(
                "p0 {i}: {:.2} {:.2} lr {:.1e} kl {:.4}",
                s.mean_return, s.success_rate, s.learning_rate, s.update.approx_kl
            );
        }
    })
    .expect("first");
    crate::train_randomized(
        src(0.22, 1e-5),
        cfg,
        Some(&first.policy),
        30,
        &mut |i, s| {
            eprintln!(
                "warm {i}: {:.2} {:.2} lr {:.1e} kl {:.4} epochs {}",
                s.mean_return, s.success_rate, s.learning_rate, s.update.approx_kl, s.update.epochs
            );
        },
    )
    .expect("warm");
}
