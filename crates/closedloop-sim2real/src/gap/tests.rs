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
