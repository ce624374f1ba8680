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

#[test]
fn a_checkpoint_with_a_nan_weight_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = dir.path().join("diverged");
    let tensors = std::collections::BTreeMap::from([(
        "policy.fc1.weight".to_string(),
        (vec![2, 2], vec![0.5f32, f32::NAN, 0.1, 0.2]),
    )]);
    closedloop_data::Checkpoint::save(&a, &tensors, &serde_json::json!({}), &serde_json::json!({}))
        .expect("save");
    fails_cleanly(
        &["checkpoint", "inspect", a.to_str().expect("utf8")],
        "tensor 'policy.fc1.weight' holds 1 non-finite value(s)",
    );
}

fn record_point_mass(out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    closedloop()
        .args([
            "-q",
            "dataset",
            "record",
            "--scene",
            "point_mass_v1",
            "--episodes",
            "1",
        ])
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .expect("run")
}

/// Paths in a dataset's metadata are confined to the dataset: an escaping `data_path`
/// template or a data file symlinked elsewhere is refused, never read.
#[test]
fn dataset_metadata_cannot_name_files_outside_the_dataset() {
    let dir = tempfile::tempdir().expect("tempdir");
    let ds = dir.path().join("ds");
    assert!(record_point_mass(&ds, &[]).status.success());
    let data = ds.join("data/chunk-000/file-000.parquet");
    let outside = dir.path().join("outside.parquet");
    std::fs::rename(&data, &outside).expect("move the data file out");
    let info = ds.join("meta/info.json");
    let text = std::fs::read_to_string(&info).expect("read");
    let d = ds.to_str().expect("utf8");
    for template in ["../../../outside.parquet", outside.to_str().expect("utf8")] {
        let edited = text.replace(
            "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
            template,
        );
        assert_ne!(edited, text, "template replaced");
        std::fs::write(&info, edited).expect("write");
        fails_cleanly(&["dataset", "validate", d], "must lie inside its folder");
        fails_cleanly(&["dataset", "info", d], "must lie inside its folder");
    }
    std::fs::write(&info, &text).expect("restore info.json");
    std::os::unix::fs::symlink(&outside, &data).expect("symlink");
    fails_cleanly(&["dataset", "validate", d], "outside the dataset folder");
}

/// `--overwrite` replaces what closedloop wrote, never a user's own folder.
#[test]
fn overwrite_refuses_a_folder_closedloop_did_not_write() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mine = dir.path().join("my_notes");
    std::fs::create_dir_all(&mine).expect("mkdir");
    std::fs::write(mine.join("thesis.tex"), b"years of work").expect("write");
    let m = mine.to_str().expect("utf8");
    fails_cleanly(
        &[
            "dataset",
            "record",
            "--scene",
            "point_mass_v1",
            "--episodes",
            "1",
            "--out",
            m,
            "--overwrite",
        ],
        "not a folder closedloop wrote",
    );
    fails_cleanly(
        &[
            "gap",
            "diagnose",
            "--scene",
            "gap_arm_v1",
            "--real",
            m,
            "--out",
            m,
            "--overwrite",
        ],
        "not a folder closedloop wrote",
    );
    assert_eq!(
        std::fs::read(mine.join("thesis.tex")).expect("kept"),
        b"years of work"
    );
    assert_eq!(entries(&mine), vec!["thesis.tex".to_string()]);
    // A dataset closedloop wrote is replaced.
    let ds = dir.path().join("ds");
    assert!(record_point_mass(&ds, &[]).status.success());
    let again = record_point_mass(&ds, &["--overwrite"]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
}

#[test]
fn a_scene_with_a_zero_timestep_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let xml = dir.path().join("zero_dt.xml");
    std::fs::write(
        &xml,
        "<mujoco><option timestep='0'/><worldbody><body><joint name='j' type='slide'/>\
         <geom size='0.1'/></body></worldbody><actuator><motor joint='j'/></actuator></mujoco>",
    )
    .expect("write");
    let out = dir.path().join("ds");
    fails_cleanly(
        &[
            "dataset",
            "record",
            "--scene",
            xml.to_str().expect("utf8"),
            "--episodes",
            "1",
            "--out",
            out.to_str().expect("utf8"),
        ],
        "timestep must be a positive number",
    );
    assert!(!out.exists());
}
