//! Bad input: one-line errors, exit code 1, no panic, no partial output.

use closedloop_e2e::{closedloop, entries};
use predicates::prelude::*;
use predicates::str::contains;

fn fails_cleanly(args: &[&str], needle: &str) {
    let out = closedloop().args(args).output().expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: stderr lacks '{needle}': {err}"
    );
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert_eq!(
        err.trim().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
}

#[test]
fn scene_camera_and_size_errors() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.xml");
    std::fs::write(&bad, "<mujoco><worldbody><body><joint type='hinge'/><geom size='0.1' type='nosuchtype'/></body></worldbody></mujoco>").expect("write");
    let out = dir.path().join("o.png");
    let o = out.to_str().expect("utf8");
    fails_cleanly(
        &["render", "--scene", bad.to_str().expect("utf8"), "--out", o],
        "bad.xml",
    );
    fails_cleanly(
        &["render", "--scene", "/no/such/file.xml", "--out", o],
        "scene not found",
    );
    fails_cleanly(
        &[
            "render",
            "--scene",
            "reacher_v1",
            "--camera",
            "nope",
            "--out",
            o,
        ],
        "unknown camera 'nope'",
    );
    fails_cleanly(
        &[
            "render",
            "--scene",
            "reacher_v1",
            "--size",
            "1000x1000",
            "--out",
            o,
        ],
        "exceeds the offscreen buffer 640x480",
    );
    fails_cleanly(
        &[
            "render",
            "--scene",
            "reacher_v1",
            "--override",
            "joint.damping:elbow=1",
            "--out",
            o,
        ],
        "unknown joint 'elbow'",
    );
    assert!(
        entries(dir.path()) == vec!["bad.xml".to_string()],
        "no output written: {:?}",
        entries(dir.path())
    );
}

#[test]
fn dataset_errors_leave_nothing_behind() {
    let dir = tempfile::tempdir().expect("tempdir");
    let ds = dir.path().join("ds");
    let d = ds.to_str().expect("utf8");
    fails_cleanly(
        &[
            "dataset",
            "record",
            "--scene",
            "reacher_v1",
            "--episodes",
            "1",
            "--camera",
            "nope",
            "--out",
            d,
        ],
        "unknown camera",
    );
    assert!(
        entries(dir.path()).is_empty(),
        "partial dataset: {:?}",
        entries(dir.path())
    );
    closedloop()
        .args([
            "dataset",
            "record",
            "--scene",
            "point_mass_v1",
            "--episodes",
            "1",
            "-q",
            "--out",
            d,
        ])
        .assert()
        .success();
    fails_cleanly(
        &[
            "dataset",
            "record",
            "--scene",
            "point_mass_v1",
            "--episodes",
            "1",
            "--out",
            d,
        ],
        "already exists",
    );
    fails_cleanly(
        &[
            "dataset",
            "validate",
            dir.path().join("none").to_str().expect("utf8"),
        ],
        "missing dataset folder",
    );
    let data = ds.join("data/chunk-000/file-000.parquet");
    let bytes = std::fs::read(&data).expect("read");
    std::fs::write(&data, &bytes[..bytes.len() - 100]).expect("truncate");
    fails_cleanly(&["dataset", "validate", d], "truncated");
    std::fs::remove_file(ds.join("meta/stats.json")).expect("rm");
    std::fs::write(&data, &bytes).expect("restore");
    fails_cleanly(&["dataset", "validate", d], "meta/stats.json");
}

#[test]
fn checkpoint_mismatch_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    use closedloop_data::Checkpoint;
    use std::collections::BTreeMap;
    let mk = |shape: Vec<usize>| {
        BTreeMap::from([(
            "policy.fc1.weight".to_string(),
            (shape.clone(), vec![0.5f32; shape.iter().product()]),
        )])
    };
    Checkpoint::save(
        &a,
        &mk(vec![4, 3]),
        &serde_json::json!({"hidden": 4}),
        &serde_json::json!({"return": -1.0}),
    )
    .expect("save");
    Checkpoint::save(
        &b,
        &mk(vec![5, 3]),
        &serde_json::json!({"hidden": 5}),
        &serde_json::json!({}),
    )
    .expect("save");
    closedloop()
        .args(["checkpoint", "inspect"])
        .arg(&a)
        .assert()
        .success()
        .stdout(contains("policy.fc1.weight").and(contains("12 parameters")));
    fails_cleanly(
        &[
            "checkpoint",
            "inspect",
            a.to_str().expect("utf8"),
            "--expect",
            b.to_str().expect("utf8"),
        ],
        "has shape [4, 3], expected [5, 3]",
    );
    std::fs::write(a.join("model.safetensors"), b"garbage").expect("corrupt");
    fails_cleanly(
        &["checkpoint", "inspect", a.to_str().expect("utf8")],
        "model.safetensors",
    );
}
