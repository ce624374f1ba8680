//! VisionPolicy: it ignores every observation dimension outside its inputs, fits a target
//! map, round-trips through JSON, and a trunk checkpoint of another architecture is refused.

use crate::policy::{HeadTrainConfig, PolicyInputs, VisionPolicy};
use crate::trunk::FrozenTrunk;
use crate::visual_env::point_names;
use closedloop_nets::VisuomotorConfig;
use closedloop_traj::policy::GlobalPolicy;
use nalgebra::DVector;

/// An observation layout: 3 "object" dims, 4 state dims, then the points.
fn layout(points: usize) -> Vec<String> {
    let mut n: Vec<String> = ["obj:x", "obj:y", "obj:z"].map(String::from).to_vec();
    n.extend((0..4).map(|i| format!("state{i}")));
    n.extend(point_names("vision", points));
    n.extend(point_names("vision0", points));
    n
}

fn policy() -> (VisionPolicy, usize) {
    let cfg = VisuomotorConfig::small()
        .with_feature_maps(4)
        .with_state_dim(4)
        .with_action_dim(2)
        .with_hidden(vec![16, 16]);
    let trunk = FrozenTrunk::random(&cfg, 1).expect("trunk");
    let names = layout(trunk.points());
    let state: Vec<String> = (0..4).map(|i| format!("state{i}")).collect();
    let inputs = PolicyInputs::resolve(&names, &state, trunk.points()).expect("inputs");
    let train = HeadTrainConfig {
        epochs: 60,
        batch: 32,
        learning_rate: 5e-3,
    };
    let dx = names.len();
    (
        VisionPolicy::new(&trunk, inputs, dx, train, 0.1).expect("policy"),
        dx,
    )
}

#[test]
fn the_object_dimensions_never_reach_the_network() {
    let (p, dx) = policy();
    let x: Vec<f64> = (0..dx).map(|i| 0.1 * (i as f64).sin()).collect();
    let mut y = x.clone();
    y[0] += 5.0;
    y[2] -= 3.0;
    assert_eq!(p.mean(&x), p.mean(&y));
    let mut z = x.clone();
    z[4] += 0.5;
    assert_ne!(p.mean(&x), p.mean(&z), "a state dimension does reach it");
}

#[test]
fn fits_a_map_of_its_inputs_and_round_trips() {
    let (mut p, dx) = policy();
    let xs: Vec<DVector<f64>> = (0..256)
        .map(|i| DVector::from_fn(dx, |d, _| (((i * 7 + d * 13) % 17) as f64 / 8.5) - 1.0))
        .collect();
    let target = |x: &DVector<f64>| DVector::from_vec(vec![0.5 * x[3] - 0.3 * x[5], x[8] * x[4]]);
    let ys: Vec<DVector<f64>> = xs.iter().map(target).collect();
    let before: f64 = xs
        .iter()
        .zip(&ys)
        .map(|(x, y)| (DVector::from_vec(p.mean(x.as_slice())) - y).norm_squared())
        .sum::<f64>()
        / (2.0 * xs.len() as f64);
    let after = p.fit(&xs, &ys, &vec![1.0; xs.len()], 3);
    assert!(after < 0.3 * before, "mse {before} -> {after}");
    let back: VisionPolicy =
        serde_json::from_str(&serde_json::to_string(&p).expect("json")).expect("back");
    assert_eq!(back.mean(xs[7].as_slice()), p.mean(xs[7].as_slice()));
    assert_eq!(back.covariance(), p.covariance());
}

#[test]
fn a_trunk_of_another_architecture_is_refused_with_the_difference() {
    let dir = tempfile::tempdir().expect("tmp");
    let theirs = VisuomotorConfig::small().with_pose_dim(18);
    let t = FrozenTrunk::random(&theirs, 0).expect("trunk");
    let tensors = closedloop_nets::named_tensors(t.net()).expect("tensors");
    let config = serde_json::json!({"kind": "visuomotor", "architecture": theirs});
    closedloop_data::Checkpoint::save(
        &dir.path().join("ck"),
        &tensors,
        &config,
        &serde_json::json!({}),
    )
    .expect("save");
    let ours = VisuomotorConfig::new(48, 64, 3);
    let e = FrozenTrunk::load(&dir.path().join("ck"), &ours)
        .expect_err("other size")
        .to_string();
    assert!(e.contains("80x64") && e.contains("64x48"), "{e}");
    let ours = VisuomotorConfig::small().with_feature_maps(16);
    let e = FrozenTrunk::load(&dir.path().join("ck"), &ours)
        .expect_err("other maps")
        .to_string();
    assert!(
        e.contains("32 feature maps") && e.contains("16 feature maps"),
        "{e}"
    );
    // The same architecture with other heads loads.
    let ok = VisuomotorConfig::small()
        .with_state_dim(25)
        .with_action_dim(8);
    let loaded = FrozenTrunk::load(&dir.path().join("ck"), &ok).expect("load");
    assert_eq!(
        closedloop_nets::named_tensors(loaded.net()).expect("t")["conv1.weight"],
        tensors["conv1.weight"]
    );
}
