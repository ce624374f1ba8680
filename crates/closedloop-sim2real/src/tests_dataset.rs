//! A LeRobot dataset as the reality: recorded episodes replay exactly (to float32 storage)
//! at the true parameters, and a dataset whose names do not match the scene is refused with
//! the offending names.

use crate::policy::ConstantPolicy;
use crate::presets::{drawer_cabinet_x, drawer_observed};
use crate::reality::{DatasetReality, Reality, SceneReality};
use crate::rollout::RolloutMode;
use crate::simopt::{SimOpt, SimOptConfig};
use crate::{ParamDistribution, ParamSpace};
use closedloop_data::{DatasetWriter, Feature, FeatureValue};
use closedloop_sim::Scene;
use std::collections::BTreeMap;
use std::path::Path;

fn write(root: &Path, names: Vec<String>, eps: &[crate::Episode], fps: u32) {
    let mut feats = BTreeMap::new();
    feats.insert("observation.state".to_string(), Feature::vector(names));
    let act: Vec<String> = [
        "joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7", "gripper",
    ]
    .iter()
    .map(|a| format!("ctrl:{a}"))
    .collect();
    feats.insert("action".to_string(), Feature::vector(act));
    let mut w = DatasetWriter::create(root, fps, None, feats, false).expect("create");
    for e in eps {
        for (t, o) in e.observations.iter().enumerate() {
            let a = &e.actions[t.min(e.actions.len() - 1)];
            w.add_frame(
                &[
                    ("observation.state", FeatureValue::Floats(o)),
                    ("action", FeatureValue::Floats(a)),
                ],
                "open the drawer",
            )
            .expect("frame");
        }
        w.end_episode().expect("end");
    }
    w.finish().expect("finish");
}

#[test]
fn a_recorded_dataset_replays_at_its_true_parameters() {
    let scene = Scene::load("drawer_v1").expect("scene");
    let names: Vec<String> = drawer_observed(true).into_iter().map(|(n, _)| n).collect();
    let hidden = vec!["body.pos:cabinet=0.1,0.85,0".parse().expect("override")];
    let mut real = SceneReality::new(scene.clone(), hidden).expect("reality");
    let mut push = ConstantPolicy(vec![0.3, -0.2, 0.1, -0.4, 0.0, 0.2, 0.0, -1.0]);
    let eps = real.rollouts(&mut push, &names, 2, 0).expect("episodes");
    let dir = tempfile::tempdir().expect("tmp");
    let root = dir.path().join("real");
    write(&root, names.clone(), &eps, 20);
    let mut ds = DatasetReality::open(&root, &scene).expect("open");
    assert_eq!(ds.len(), 2);
    let rec = ds.rollouts(&mut push, &names, 2, 0).expect("recorded");
    assert_eq!(rec[0].observations.len(), 101);
    assert_eq!(rec[0].actions.len(), 100);
    let space = ParamSpace::new(drawer_cabinet_x(), &scene).expect("space");
    let cfg = SimOptConfig {
        observed: drawer_observed(true),
        mode: RolloutMode::OpenLoop,
        real_episodes: 2,
        ..Default::default()
    };
    let init = ParamDistribution::diagonal(&[0.0], &[0.05]).expect("dist");
    let opt = SimOpt::new(cfg, scene, space, Vec::new(), init).expect("simopt");
    let c = opt
        .costs(&[vec![0.1], vec![0.0]], &rec, &mut push)
        .expect("costs");
    assert!(c[0] < 1e-4, "{c:?}");
    assert!(c[1] > 100.0 * c[0].max(1e-6), "{c:?}");
}

#[test]
fn a_dataset_that_does_not_match_the_scene_is_refused_by_name() {
    let scene = Scene::load("drawer_v1").expect("scene");
    let dir = tempfile::tempdir().expect("tmp");
    let ep = crate::Episode {
        start: crate::Start::Seed(0),
        observations: vec![vec![0.0, 0.0]; 3],
        actions: vec![vec![0.0; 8]; 2],
        success: None,
        episode_return: None,
    };
    let bad = dir.path().join("bad");
    write(
        &bad,
        vec!["qpos:joint1".into(), "qpos:elbow_of_another_robot".into()],
        std::slice::from_ref(&ep),
        20,
    );
    let e = DatasetReality::open(&bad, &scene)
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("elbow_of_another_robot"), "{e}");
    let slow = dir.path().join("slow");
    write(
        &slow,
        vec!["qpos:joint1".into(), "qpos:joint2".into()],
        &[ep],
        10,
    );
    let e = DatasetReality::open(&slow, &scene)
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("10 fps") && e.contains("20 Hz"), "{e}");
}
