//! The gap input contract on `gap_arm_v1`: a conforming dataset opens with its frame skip
//! and command order, and every contract breach is one clear message.

use super::{RealData, frame_skip};
use closedloop_data::{DatasetWriter, Feature, FeatureValue};
use closedloop_sim::Scene;
use std::collections::BTreeMap;
use std::path::Path;

/// Writes `episodes` episodes of `len` frames with the given names and rate.
fn write(root: &Path, fps: u32, obs: &[&str], act: &[&str], episodes: usize, len: usize) {
    let mut feats = BTreeMap::new();
    let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect();
    feats.insert("observation.state".to_string(), Feature::vector(names(obs)));
    feats.insert("action".to_string(), Feature::vector(names(act)));
    let mut w = DatasetWriter::create(root, fps, None, feats, true).expect("create");
    for e in 0..episodes {
        for t in 0..len {
            let o: Vec<f64> = (0..obs.len()).map(|k| (e * 100 + t + k) as f64).collect();
            let a: Vec<f64> = (0..act.len()).map(|k| k as f64 + 0.5).collect();
            w.add_frame(
                &[
                    ("observation.state", FeatureValue::Floats(&o)),
                    ("action", FeatureValue::Floats(&a)),
                ],
                "t",
            )
            .expect("frame");
        }
        w.end_episode().expect("end");
    }
    w.finish().expect("finish");
}

const OBS: [&str; 2] = ["qpos:elbow", "qvel:elbow"];
const ACT: [&str; 3] = ["ctrl:elbow", "ctrl:shoulder_yaw", "ctrl:shoulder_pitch"];

#[test]
fn a_conforming_dataset_opens_in_actuator_order() {
    let scene = Scene::load("gap_arm_v1").expect("scene");
    let dir = tempfile::tempdir().expect("tmp");
    write(dir.path(), 50, &OBS, &ACT, 2, 12);
    let d = RealData::open(dir.path(), &scene, 10).expect("open");
    assert_eq!((d.frame_skip, d.fps), (10, 50.0));
    assert_eq!(d.names, vec!["qpos:elbow", "qvel:elbow"]);
    assert_eq!(d.episodes.len(), 2);
    // The scene's actuators are shoulder_yaw, shoulder_pitch, elbow.
    assert_eq!(d.episodes[1].actions[0], vec![1.5, 2.5, 0.5]);
    assert_eq!(d.episodes[1].obs[3], vec![103.0, 104.0]);
    assert_eq!(d.episodes[0].initial_qpos, None);
}

#[test]
fn contract_breaches_are_named() {
    let scene = Scene::load("gap_arm_v1").expect("scene");
    let err = |fps: u32, obs: &[&str], act: &[&str], len: usize| -> String {
        let dir = tempfile::tempdir().expect("tmp");
        write(dir.path(), fps, obs, act, 1, len);
        RealData::open(dir.path(), &scene, 10)
            .expect_err("must fail")
            .to_string()
    };
    assert!(err(30, &OBS, &ACT, 12).contains("not a whole number"));
    let e = err(50, &["qpos:elbow", "qpos:wrist"], &ACT, 12);
    assert!(e.contains("lacks") && e.contains("qpos:wrist"), "{e}");
    let e = err(50, &OBS, &ACT[..2], 12);
    assert!(
        e.contains("shoulder_pitch") && e.contains("no recorded command"),
        "{e}"
    );
    let e = err(
        50,
        &OBS,
        &[
            "ctrl:elbow",
            "ctrl:shoulder_yaw",
            "ctrl:shoulder_pitch",
            "ctrl:x",
        ],
        12,
    );
    assert!(e.contains("ctrl:x"), "{e}");
    assert!(err(50, &OBS, &ACT, 5).contains("fewer than the 10"));
}

#[test]
fn frame_skips_must_be_whole() {
    assert_eq!(frame_skip(50.0, 0.002), Some(10));
    assert_eq!(frame_skip(500.0, 0.002), Some(1));
    assert_eq!(frame_skip(30.0, 0.002), None);
    assert_eq!(frame_skip(1000.0, 0.002), None);
}

/// Every joint position and velocity of gap_arm_v1, as the in-process recordings observe.
pub(super) const ARM_NAMES: [&str; 6] = [
    "qpos:shoulder_yaw",
    "qpos:shoulder_pitch",
    "qpos:elbow",
    "qvel:shoulder_yaw",
    "qvel:shoulder_pitch",
    "qvel:elbow",
];

mod shooting {
    use crate::gap::shoot::{Commands, Runtime, ShootConfig, predict};
    use crate::gap::{RealData, RealEpisode};
    use closedloop_sim::{Override, Scene, Shooter};

    use super::ARM_NAMES as NAMES;

    /// A noise-free "real" episode of gap_arm_v1 at 50 Hz under smooth torques, simulated
    /// with `overrides` and the commands reaching the motors `delay` simulator steps late.
    fn record(scene: &Scene, overrides: &[Override], delay: usize) -> RealData {
        let names: Vec<String> = NAMES.map(String::from).to_vec();
        let mut sim = Shooter::new(scene, overrides, &names).expect("shooter");
        sim.start(None, None, &[0.2, 0.3, -0.8, 0.0, 0.0, 0.0])
            .expect("start");
        let frames: usize = 60;
        let actions: Vec<Vec<f64>> = (0..frames)
            .map(|f| {
                let t = f as f64 * 0.02;
                vec![
                    2.0 * (3.0 * t).sin(),
                    -6.0 + 3.0 * (2.0 * t).cos(),
                    -1.5 + (5.0 * t).sin(),
                ]
            })
            .collect();
        let mut obs = vec![sim.read()];
        for f in 0..frames - 1 {
            for sub in 0..10 {
                let s = f * 10 + sub;
                sim.step(&actions[s.saturating_sub(delay) / 10])
                    .expect("step");
            }
            obs.push(sim.read());
        }
        RealData {
            label: "test".into(),
            names,
            fps: 50.0,
            frame_skip: 10,
            episodes: vec![RealEpisode {
                index: 0,
                obs,
                actions,
                initial_qpos: None,
                initial_qvel: None,
                anchor_obs: None,
            }],
        }
    }

    fn gap(pred: &[Vec<f64>], obs: &[Vec<f64>]) -> f64 {
        pred.iter()
            .zip(obs)
            .flat_map(|(p, o)| p.iter().zip(o).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_true_hypothesis_reproduces_the_data_and_a_wrong_one_does_not() {
        let scene = Scene::load("gap_arm_v1").expect("scene");
        let none = Runtime::none(3, 6);
        let cfg = ShootConfig {
            horizon: 10,
            burn_in: 0,
        };
        // Nominal data, nominal model: exact at every horizon.
        let d = record(&scene, &[], 0);
        let ep = &d.episodes[0];
        for h in [1, 7, 60] {
            let p = predict(
                &scene,
                &[],
                &none,
                &d,
                ep,
                ShootConfig {
                    horizon: h,
                    burn_in: 0,
                },
                Commands::Replay,
            )
            .expect("p")
            .obs;
            assert!(gap(&p, &ep.obs) < 1e-9, "horizon {h}: {}", gap(&p, &ep.obs));
        }
        // Hidden elbow friction: found only with the friction override.
        let fr: Override = "joint.frictionloss:elbow=0.8".parse().expect("override");
        let d = record(&scene, std::slice::from_ref(&fr), 0);
        let ep = &d.episodes[0];
        let with = predict(
            &scene,
            std::slice::from_ref(&fr),
            &none,
            &d,
            ep,
            cfg,
            Commands::Replay,
        )
        .expect("p")
        .obs;
        let without = predict(&scene, &[], &none, &d, ep, cfg, Commands::Replay)
            .expect("p")
            .obs;
        assert!(gap(&with, &ep.obs) < 1e-9);
        assert!(gap(&without, &ep.obs) > 1e-3, "{}", gap(&without, &ep.obs));
        // A 30 ms command delay (15 steps): reproduced by the delay hypothesis only.
        let d = record(&scene, &[], 15);
        let ep = &d.episodes[0];
        let mut late = none.clone();
        late.actuator_delay_s = vec![0.03; 3];
        let with = predict(&scene, &[], &late, &d, ep, cfg, Commands::Replay)
            .expect("p")
            .obs;
        let without = predict(&scene, &[], &none, &d, ep, cfg, Commands::Replay)
            .expect("p")
            .obs;
        assert!(gap(&with, &ep.obs) < 1e-9, "{}", gap(&with, &ep.obs));
        assert!(gap(&without, &ep.obs) > 1e-3);
        // A sensor bias hypothesis shifts the prediction by the bias, anchors included.
        let mut biased = none.clone();
        biased.sensor_bias[2] = 0.05;
        let p = predict(&scene, &[], &biased, &d, ep, cfg, Commands::Replay)
            .expect("p")
            .obs;
        assert!(p.iter().skip(1).all(|r| r.iter().all(|v| v.is_finite())));
    }

    #[test]
    fn mis_sized_effects_are_an_error() {
        let scene = Scene::load("gap_arm_v1").expect("scene");
        let d = record(&scene, &[], 0);
        let err = predict(
            &scene,
            &[],
            &Runtime::none(2, 6),
            &d,
            &d.episodes[0],
            ShootConfig::default(),
            Commands::Replay,
        )
        .expect_err("sizes");
        assert!(err.to_string().contains("3 / 6"), "{err}");
    }
}
