//! The TCN-reward environment's observation layout, and one PILQR iteration of imitation
//! end to end with an untrained TCN.

use crate::generate::{RenderConfig, SequenceSpec, render_sequence};
use crate::imitate::{ImitationConfig, imitate};
use crate::model::Embedder;
use crate::motion::SequenceKind;
use crate::reward::TcnReward;
use crate::tcn_env::TcnEnv;
use crate::train::TrainConfig;
use closedloop_core::Env;
use closedloop_nets::Backend;
use closedloop_sim::task::PourActor;
use closedloop_sim::{OffscreenCamera, Scene};
use std::sync::Arc;

#[test]
fn the_env_carries_joints_features_and_the_step_target_and_imitation_runs() {
    let scene = Scene::load("pour_v1").expect("scene");
    let device = Backend::Flex.device().expect("device");
    let cfg = TrainConfig::default().net_config(96, 96);
    let net = closedloop_nets::device::try_seeded(&device, 3, || cfg.init(&device)).expect("net");
    let embedder = Arc::new(Embedder::Net(Box::new(net), device));
    let render = RenderConfig {
        width: 96,
        height: 96,
        views: vec!["moving".into()],
        stride: 1,
    };
    let mut cam = OffscreenCamera::new(&scene.model, 96, 96, false).expect("EGL");
    let demo = render_sequence(
        &scene,
        SequenceSpec {
            kind: SequenceKind::Pour,
            actor: PourActor::Human,
            palette: crate::appearance::Palette::HeldOut,
            seed: 4,
            held: true,
        },
        &render,
        &mut cam,
    )
    .expect("demo");
    assert!(
        demo.labels[0].hand_contact,
        "the held demonstration starts holding"
    );
    assert!(demo.labels.last().expect("labels").in_recipient >= 10);
    let frames: Vec<&[u8]> = demo.views[0].iter().map(Vec::as_slice).collect();
    let target = embedder.embed_rgb(&frames, 96, 96).expect("embed");
    assert_eq!((target.len(), target[0].len()), (100, 32));
    let mut env = TcnEnv::new(
        &scene,
        Arc::clone(&embedder),
        Arc::new(target.clone()),
        TcnReward::default(),
        "fixed",
        (96, 96),
    )
    .expect("env");
    let names = &env.spec().observation.names;
    assert_eq!(names.len(), 8 + 64);
    assert_eq!(
        (names[0].as_str(), names[8].as_str(), names[40].as_str()),
        ("qpos:robot_x", "tcn:0", "tcn_target:0")
    );
    let x = env.reset(1).expect("reset");
    assert!((x[40] - f64::from(target[0][0])).abs() < 1e-6);
    let step = env.step(&x[..4]).expect("step");
    assert!(
        (step.obs[40] - f64::from(target[1][0])).abs() < 1e-6,
        "the target follows the step"
    );
    assert!(step.reward < 0.0 && step.info.reward_terms[0].0 == "tcn");
    let config = ImitationConfig {
        iterations: 1,
        samples: 4,
        ..ImitationConfig::default()
    };
    let out = imitate(&scene, embedder, target, &config, 2, &mut |_| {}).expect("imitate");
    assert_eq!(out.curve.len(), 2);
    assert_eq!(out.beads_total, 35);
    assert!(out.curve.iter().all(|p| p.beads <= 35 && p.reward < 0.0));
    assert!(out.curve[1].mean_cost.is_some_and(f64::is_finite));
}

/// The control runs of `docs/results/tcn.md`, at the imitation experiment's full budget
/// (about 3 min each): PILQR on the task's privileged cost, and on the oracle cost of a
/// held robot pour's poses.
/// `cargo test -p closedloop-tcn --lib control -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement of a few minutes, not a check"]
fn state_cost_controls() {
    let scene = Scene::load("pour_v1").expect("scene");
    let config = ImitationConfig::default();
    let render = RenderConfig {
        width: 32,
        height: 32,
        views: vec!["fixed".into()],
        stride: 1,
    };
    let mut cam = OffscreenCamera::new(&scene.model, 32, 32, false).expect("EGL");
    let demo = render_sequence(
        &scene,
        SequenceSpec {
            kind: SequenceKind::Pour,
            actor: PourActor::Robot,
            palette: crate::appearance::Palette::Train,
            seed: config.instance_seed,
            held: true,
        },
        &render,
        &mut cam,
    )
    .expect("demo");
    eprintln!(
        "demonstration: {} beads",
        demo.labels.last().expect("labels").in_recipient
    );
    for (name, cost) in [
        ("privileged", None),
        ("oracle", Some(crate::imitate::oracle_cost(&demo.palm))),
    ] {
        let out = crate::imitate::state_cost_control(&scene, cost, &config, 2, &mut |p| {
            eprintln!(
                "{name}: iteration {}: {} beads, cost {:?}",
                p.iteration, p.beads, p.mean_cost
            );
        })
        .expect("control");
        assert_eq!(out.curve.len(), config.iterations + 1);
    }
}
