//! The diagnosis on data recorded in-process (a PD-tracking arm with a hidden effect and
//! measurement noise), the effect-to-override mapping and the split's errors. The
//! benchmark in bench/gap checks the same on data made without any shared code.

use super::contract::split;
use super::diagnose::{DiagnoseConfig, diagnose};
use super::effects::{Effect, catalog};
use super::fit::FitConfig;
use super::hypothesis::realize;
use super::scales::DataScales;
use super::shoot::Commands;
use super::{RealData, RealEpisode};
use closedloop_core::seed::{rng_from_seed, standard_normal};
use closedloop_sim::overrides::Param;
use closedloop_sim::{Override, Scene, Shooter};

use super::tests::ARM_NAMES as NAMES;

/// `episodes` episodes of gap_arm_v1 at 50 Hz under PD tracking of smooth targets computed
/// from the noisy readings, simulated with `overrides`.
fn record(scene: &Scene, overrides: &[Override], episodes: usize, frames: usize) -> RealData {
    let names: Vec<String> = NAMES.map(String::from).to_vec();
    let mut rng = rng_from_seed(11);
    let mut out = Vec::new();
    for e in 0..episodes {
        let mut sim = Shooter::new(scene, overrides, &names).expect("shooter");
        let phase = e as f64 * 0.9;
        let target = |t: f64| {
            [
                0.4 * (0.7 * t + phase).sin(),
                0.3 + 0.3 * (1.1 * t + phase).sin(),
                -0.6 + 0.5 * (1.7 * t + 2.0 * phase).cos(),
            ]
        };
        let q0 = target(0.0);
        sim.start(None, None, &[q0[0], q0[1], q0[2], 0.0, 0.0, 0.0])
            .expect("start");
        let (mut obs, mut actions) = (Vec::new(), Vec::new());
        for f in 0..frames {
            let noisy: Vec<f64> = sim
                .read()
                .iter()
                .enumerate()
                .map(|(k, v)| v + if k < 3 { 2e-4 } else { 5e-3 } * standard_normal(&mut rng))
                .collect();
            let goal = target(f as f64 * 0.02);
            let u: Vec<f64> = (0..3)
                .map(|j| {
                    let gravity = if j == 1 {
                        -6.0
                    } else if j == 2 {
                        -1.5
                    } else {
                        0.0
                    };
                    (10.0 * (goal[j] - noisy[j]) - 0.5 * noisy[3 + j] + gravity).clamp(-8.0, 8.0)
                })
                .collect();
            for _ in 0..10 {
                sim.step(&u).expect("step");
            }
            obs.push(noisy);
            actions.push(u);
        }
        out.push(RealEpisode {
            index: e,
            obs,
            actions,
            initial_qpos: None,
            initial_qvel: None,
            anchor_obs: None,
        });
    }
    RealData {
        label: "in-process".into(),
        names,
        fps: 50.0,
        frame_skip: 10,
        episodes: out,
    }
}

#[test]
fn a_hidden_damping_is_named_fitted_and_shrinks_the_heldout_gap() {
    let scene = Scene::load("gap_arm_v1").expect("scene");
    let hidden: Override = "joint.damping:elbow=1.2".parse().expect("override");
    let data = record(&scene, &[hidden], 8, 60);
    let cfg = DiagnoseConfig {
        horizons: vec![10],
        fit: FitConfig {
            screen_episodes: 4,
            refine_top: 3,
            ..FitConfig::default()
        },
        max_effects: 1,
        ..DiagnoseConfig::default()
    };
    let d = diagnose(&scene, &data, Commands::Replay, &cfg, &|_| {}).expect("diagnose");
    let v = &d.verdict;
    assert!(v.explained, "{}", v.summary);
    assert_eq!(
        (v.effects[0].effect, v.effects[0].target.as_str()),
        (Effect::JointDamping, "elbow")
    );
    assert!(
        (v.effects[0].value / 1.2 - 1.0).abs() < 0.15,
        "{}",
        v.summary
    );
    assert!(v.heldout_shrink > 0.7, "{}", v.summary);
    assert!(
        d.location.dims[0].name.ends_with(":elbow"),
        "{:?}",
        d.location.dims
    );
}

#[test]
fn nominal_data_has_no_gap() {
    let scene = Scene::load("gap_arm_v1").expect("scene");
    // Enough scored frames after the 13-frame burn-in for the noise model's lag fit.
    let data = record(&scene, &[], 8, 80);
    let cfg = DiagnoseConfig {
        horizons: vec![10],
        fit: FitConfig {
            screen_episodes: 3,
            refine_top: 2,
            iterations: 2,
            ..FitConfig::default()
        },
        max_effects: 1,
        ..DiagnoseConfig::default()
    };
    let d = diagnose(&scene, &data, Commands::Replay, &cfg, &|_| {}).expect("diagnose");
    assert!(
        d.verdict.explained && d.verdict.effects.is_empty(),
        "{}",
        d.verdict.summary
    );
    assert!(
        d.verdict.summary.starts_with("no gap"),
        "{}",
        d.verdict.summary
    );
}

#[test]
fn effects_become_the_documented_overrides_and_runtime_effects() {
    let scene = Scene::load("gap_push_v1").expect("scene");
    let names: Vec<String> = ["qpos:shoulder", "qvel:shoulder"]
        .map(String::from)
        .to_vec();
    let data = RealData {
        label: "t".into(),
        names: names.clone(),
        fps: 50.0,
        frame_skip: 10,
        episodes: vec![RealEpisode {
            index: 0,
            obs: vec![vec![0.1, 0.5], vec![0.2, -0.5], vec![0.1, 0.5]],
            actions: vec![vec![1.0, -0.5]; 3],
            initial_qpos: None,
            initial_qvel: None,
            anchor_obs: None,
        }],
    };
    let cands = catalog(&scene, &names, &DataScales::measure(&scene, &data));
    let find = |e: Effect, t: &str| {
        super::effects::find(&cands, e, t)
            .unwrap_or_else(|| panic!("no candidate {}:{t}", e.name()))
    };
    // Every library effect the scene admits has per-element and `all` candidates.
    for e in Effect::ALL {
        assert!(cands.iter().any(|c| c.effect == e), "{} missing", e.name());
        assert!(
            cands
                .iter()
                .all(|c| c.grid.iter().all(|v| c.clamp(*v) == *v))
        );
    }
    let h = [
        (find(Effect::ActuatorGain, "elbow"), 0.5),
        (find(Effect::ActuatorSaturation, "shoulder"), 2.0),
        (find(Effect::JointFriction, "all"), 0.05),
        (find(Effect::BodyMass, "puck"), 2.0),
        (find(Effect::ContactFriction, "table"), 0.7),
        (find(Effect::ActuatorDelay, "shoulder"), 0.03),
        (find(Effect::SensorBias, "qvel:shoulder"), -0.1),
    ];
    let (ov, rt) = realize(&scene, names.len(), &h);
    let get = |p: Param, o: &str| {
        ov.iter()
            .find(|x| x.param == p && x.object == o)
            .map(|x| x.value[0])
            .unwrap_or_else(|| panic!("no {} on {o}: {ov:?}", p.label()))
    };
    assert_eq!(get(Param::ActuatorGain, "elbow"), 0.5);
    assert_eq!(get(Param::ActuatorForceLimit, "shoulder"), 2.0);
    for j in ["shoulder", "elbow", "puck_x", "puck_y", "puck_z"] {
        assert_eq!(get(Param::JointFrictionloss, j), 0.05);
    }
    assert!((get(Param::BodyMass, "puck") - 0.4).abs() < 1e-12);
    assert_eq!(get(Param::GeomFriction, "table"), 0.7);
    assert_eq!(rt.actuator_delay_s, vec![0.03, 0.0]);
    assert_eq!(rt.sensor_bias, vec![0.0, -0.1]);
    // The overrides apply to the scene.
    scene.with_overrides(&ov).expect("applies");
}

#[test]
fn splits_are_seeded_and_empty_ones_are_errors() {
    let (train, held) = split(20, 0.3, 0).expect("split");
    assert_eq!((train.len(), held.len()), (14, 6));
    assert_eq!(split(20, 0.3, 0).expect("again").1, held);
    assert!(train.iter().all(|e| !held.contains(e)));
    let e = split(2, 0.1, 0).expect_err("empty").to_string();
    assert!(e.contains("held-out split is empty"), "{e}");
    let e = split(1, 0.9, 0).expect_err("none left").to_string();
    assert!(e.contains("no training episodes"), "{e}");
}

#[test]
fn the_missing_force_is_placed_on_its_joint() {
    let scene = Scene::load("gap_arm_v1").expect("scene");
    let hidden: Override = "joint.stiffness:shoulder_pitch=4"
        .parse()
        .expect("override");
    let data = record(&scene, &[hidden], 4, 60);
    let sigma = super::score::noise_levels(&data, 1e-6);
    let shares = super::forces::force_shares(&scene, &data, &sigma, &[0, 1, 2, 3]);
    assert_eq!(shares.len(), 3, "{shares:?}");
    assert_eq!(shares[0].name, "shoulder_pitch", "{shares:?}");
    assert!(shares[0].share > 0.6, "{shares:?}");
}
