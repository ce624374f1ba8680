//! `closedloop visuomotor` end to end on a tiny budget: demonstrations → pose data → pose
//! pre-training → PI-GPS with the visuomotor policy, stopped after one iteration and resumed
//! → evaluation; and the bad inputs of the issue (demonstrations of another scene, pose
//! images of another size, a trunk of another architecture), each one line, no run left.

use closedloop_e2e::closedloop;
use predicates::prelude::*;
use predicates::str::contains;
use std::path::Path;

#[test]
fn the_visuomotor_pipeline_runs_resumes_and_refuses_bad_input() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = |s: &str| tmp.path().join(s);
    closedloop()
        .args([
            "--quiet",
            "visuomotor",
            "demos",
            "--scene",
            "arm7_door_v1",
            "--count",
            "2",
            "--out",
        ])
        .arg(p("demos"))
        .assert()
        .success();
    closedloop()
        .args([
            "--quiet",
            "visuomotor",
            "pose-data",
            "--scene",
            "arm7_door_v1",
            "--budget",
            "tiny",
            "--out",
        ])
        .arg(p("pose"))
        .assert()
        .success();
    closedloop()
        .args([
            "--quiet",
            "train",
            "pose",
            "--label",
            "observation.pose",
            "--epochs",
            "1",
            "--run",
            "pose",
            "--dataset",
        ])
        .arg(p("pose"))
        .arg("--checkpoints")
        .arg(p("ck"))
        .assert()
        .success();
    let trunk = p("ck/pose/final");
    let gps_with = |trunk: &Path, extra: &[&str]| {
        let mut c = closedloop();
        c.args([
            "--quiet",
            "visuomotor",
            "gps",
            "--scene",
            "arm7_door_v1",
            "--budget",
            "tiny",
            "--threads",
            "2",
            "--run",
            "vm",
            "--demos",
        ])
        .arg(p("demos"))
        .arg("--trunk")
        .arg(trunk)
        .arg("--checkpoints")
        .arg(p("ck"))
        .args(extra);
        c
    };
    let gps = |extra: &[&str]| gps_with(&trunk, extra);
    gps(&["--max-iterations", "1"]).assert().success();
    let run = p("ck/vm");
    let lines = |f: &str| {
        std::fs::read_to_string(run.join(f))
            .expect("read")
            .lines()
            .count()
    };
    assert_eq!(lines("metrics.jsonl"), 1);
    assert!(run.join("state.json").is_file() && run.join("iter_0/model.safetensors").is_file());
    assert!(!run.join("final").exists());
    // Resuming with other settings (another phase after the initialisation, other head
    // epochs) is refused in one line naming them, and leaves the run as it was.
    gps(&["--resume", "--after-init", "local", "--head-epochs", "7"])
        .assert()
        .failure()
        .stderr(
            contains("--resume keeps the run's settings")
                .and(contains("after_init"))
                .and(contains("head"))
                .and(predicate::function(|s: &str| s.trim().lines().count() == 1)),
        );
    assert_eq!(lines("metrics.jsonl"), 1);
    gps(&["--resume"]).assert().success();
    assert_eq!(
        lines("metrics.jsonl"),
        2,
        "the resumed run did only the missing iteration"
    );
    for f in [
        "final/model.safetensors",
        "final/config.json",
        "training.png",
    ] {
        assert!(run.join(f).is_file(), "{f}");
    }
    let cfg: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(run.join("final/config.json")).expect("read"),
    )
    .expect("json");
    assert_eq!(cfg["kind"], "visuomotor-policy");
    let state = cfg["inputs"]["state"].as_array().expect("state names");
    assert_eq!(state.len(), 25);
    // The input layout a PyTorch user needs: points, first points, state, summing to the
    // head's first layer.
    let layout = &cfg["input_layout"];
    assert_eq!(
        layout["order"],
        serde_json::json!(["points", "first_points", "state"])
    );
    let sizes: Vec<u64> = layout["sizes"]
        .as_array()
        .expect("sizes")
        .iter()
        .map(|v| v.as_u64().expect("size"))
        .collect();
    assert_eq!(sizes[2], 25);
    assert_eq!(sizes[0], sizes[1]);
    assert_eq!(layout["total"].as_u64(), Some(sizes.iter().sum()));
    assert_eq!(cfg["head"]["layers"][0]["in"], layout["total"]);
    assert_eq!(layout["state"], cfg["inputs"]["state"]);
    assert!(
        state
            .iter()
            .all(|n| !n.as_str().unwrap_or("").contains("handle"))
    );
    closedloop()
        .args(["visuomotor", "eval", "--instances", "2", "--run"])
        .arg(&run)
        .assert()
        .success()
        .stdout(contains("test instances"));

    // Demonstrations of the door given to the pick-and-place task.
    closedloop()
        .args([
            "visuomotor",
            "gps",
            "--scene",
            "arm7_pickplace_v1",
            "--budget",
            "tiny",
            "--run",
            "bad",
            "--demos",
        ])
        .arg(p("demos"))
        .arg("--trunk")
        .arg(&trunk)
        .arg("--checkpoints")
        .arg(p("ck"))
        .assert()
        .failure()
        .stderr(
            contains("demonstrations of arm7_door_v1, not arm7_pickplace_v1")
                .and(predicate::function(|s: &str| s.trim().lines().count() == 1)),
        );
    // Pose images of another size than the run asks for.
    closedloop()
        .args([
            "train",
            "pose",
            "--label",
            "observation.pose",
            "--size",
            "160x128",
            "--run",
            "bad2",
            "--dataset",
        ])
        .arg(p("pose"))
        .arg("--checkpoints")
        .arg(p("ck"))
        .assert()
        .failure()
        .stderr(contains("80x64").and(contains("160x128")));
    // A trunk of another architecture (another image size).
    gps(&["--size", "64x48", "--overwrite"])
        .assert()
        .failure()
        .stderr(contains("the trunk is for 80x64"));
    // Not a visuomotor checkpoint at all.
    gps_with(&run.join("final"), &["--overwrite"])
        .assert()
        .failure()
        .stderr(contains("not a visuomotor checkpoint"));
    for bad in ["bad", "bad2"] {
        assert!(!p("ck").join(bad).exists(), "{bad} left a run folder");
    }
}
