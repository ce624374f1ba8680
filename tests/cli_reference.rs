//! The chapter-3 reference scene end to end: `train traj` with the reference settings on
//! `gripper_pusher_ref_v1`, `eval --json`'s per-episode records, `experiment fig3.3-gripper
//! --scene ref` at the tiny budget, and clear errors on bad input (no run or report folder
//! left behind).

use closedloop_e2e::{closedloop, train_traj as train, traj_history as history};
use predicates::prelude::*;
use predicates::str::contains;

/// `fig3.3-gripper --scene ref` at the tiny budget: its results.json and report.md.
fn tiny_report() -> (tempfile::TempDir, std::path::PathBuf) {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("ref");
    closedloop()
        .args([
            "--quiet",
            "experiment",
            "fig3.3-gripper",
            "--scene",
            "ref",
            "--budget",
            "tiny",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    for m in ["PI2", "LQR-FLM", "PILQR"] {
        assert!(md.contains(m), "{m} missing from the report");
    }
    for c in 0..4 {
        let png = format!("gripper_ref_condition{c}.png");
        assert!(md.contains(&png));
        let bytes = std::fs::read(out.join(&png)).expect("png");
        assert_eq!(&bytes[..4], b"\x89PNG");
    }
    (tmp, out)
}

#[test]
fn pilqr_pushes_the_block_on_the_reference_gripper_pusher_and_eval_reports_each_episode() {
    let tmp = tempfile::tempdir().expect("tmp");
    let args = [
        "--algo",
        "pilqr",
        "--task",
        "gripper_pusher_ref_v1",
        "--conditions",
        "thesis:1",
        "--iterations",
        "6",
        "--samples",
        "8",
        "--run",
        "ref",
    ];
    train(tmp.path(), &args).success();
    let h = history(&tmp.path().join("ref"));
    let cost = |i: usize| h[i]["mean_cost"].as_f64().expect("cost");
    let dist = |i: usize| h[i]["final_distance"][0].as_f64().expect("distance");
    // Reference settings on the easy condition: the block moves most of the way (0.82–0.95 m
    // → 0.30–0.33 m over seeds 0–2 in release builds) and the cost collapses.
    assert!(cost(5) < 0.3 * cost(0), "cost {} -> {}", cost(0), cost(5));
    assert!(
        dist(5) < 0.5 * dist(0),
        "distance {} -> {}",
        dist(0),
        dist(5)
    );
    let json = tmp.path().join("eval.json");
    closedloop()
        .args(["--quiet", "eval", "--checkpoint"])
        .arg(tmp.path().join("ref/final"))
        .arg("--json")
        .arg(&json)
        .assert()
        .success();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("valid");
    let per = v["local_train"]["per_episode"]
        .as_array()
        .expect("per_episode");
    assert_eq!(per.len(), 1);
    assert!(per[0]["final_distance"].as_f64().is_some_and(|d| d > 0.0));
    assert!(per[0]["success"].is_boolean());
    assert_eq!(v["local_train"]["distance"], "block_goal");
}

#[test]
fn gripper_pusher_comparison_runs_on_the_reference_scene() {
    let (_tmp, out) = tiny_report();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("valid json");
    assert_eq!(json["scene"], "gripper_pusher_ref_v1");
    // Every run evaluates its four conditions' controllers without noise.
    for r in json["results"].as_array().expect("results") {
        assert_eq!(r["noise_free"].as_array().map(Vec::len), Some(4));
    }
}

#[test]
fn bad_reference_requests_are_clear_errors() {
    let tmp = tempfile::tempdir().expect("tmp");
    train(
        tmp.path(),
        &[
            "--task",
            "gripper_pusher_ref_v1",
            "--conditions",
            "thesis:9",
            "--run",
            "z",
        ],
    )
    .failure()
    .stderr(contains("condition 9").and(contains("4 hand-placed conditions")));
    train(
        tmp.path(),
        &["--init", "lqr", "--task", "gripper_pusher_v1", "--run", "w"],
    )
    .failure()
    .stderr(contains("--init lqr"));
    train(
        tmp.path(),
        &[
            "--task",
            "gripper_pusher_ref_v1",
            "--samples",
            "1",
            "--run",
            "v",
        ],
    )
    .failure()
    .stderr(contains("at least 2"));
    train(
        tmp.path(),
        &["--task", "reacher_ref_v1", "--on-policy", "--run", "u"],
    )
    .failure()
    .stderr(contains("on-policy sampling is an MDGPS option"));
    for run in ["z", "w", "v", "u"] {
        assert!(
            !tmp.path().join(run).exists(),
            "run folder {run} left behind"
        );
    }
    let out = tmp.path().join("never-ref");
    closedloop()
        .args(["experiment", "fig2.6-point-mass", "--scene", "ref", "--out"])
        .arg(&out)
        .assert()
        .failure()
        .stderr(contains("has no reference scene").and(contains("fig3.3-gripper")));
    assert!(!out.exists());
    closedloop()
        .args(["experiment", "fig3.3-gripper", "--scene", "mine"])
        .assert()
        .failure()
        .stderr(contains("expected project or ref"));
}

#[test]
fn reacher_comparison_runs_on_the_reference_reacher() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("reacher-ref");
    closedloop()
        .args(["--quiet", "experiment", "fig3.3-reacher", "--scene", "ref"])
        .args(["--budget", "tiny", "--out"])
        .arg(&out)
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(
        md.contains("reacher_ref_v1") && md.contains("--scene ref"),
        "{md}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("parse");
    assert_eq!(json["scene"], "reacher_ref_v1");
    for r in json["results"].as_array().expect("results") {
        let d = r["final"].as_f64().expect("final distance");
        // Inside the arena: the arm is 0.21 m long and the target within 0.2 m of the base.
        assert!(d.is_finite() && (0.0..0.45).contains(&d), "{r}");
    }
}

#[test]
fn door_comparison_runs_on_the_reference_door() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("door-ref");
    closedloop()
        .args(["--quiet", "experiment", "fig3.4-door", "--scene", "ref"])
        .args(["--budget", "tiny", "--out"])
        .arg(&out)
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(md.contains("door_ref_v1") && md.contains("hinge"), "{md}");
    for c in 0..4 {
        let png = format!("door_ref_condition{c}.png");
        assert!(md.contains(&png), "{png} not in the report");
        assert_eq!(
            &std::fs::read(out.join(&png)).expect("png")[..4],
            b"\x89PNG"
        );
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("parse");
    assert_eq!(json["scene"], "door_ref_v1");
    // The MDGPS-PILQR network's section: on-policy, joint angles and velocities only (7 + 7
    // of the 38 state values), tested from random positions.
    assert!(md.contains("MDGPS-PILQR network"), "{md}");
    let net = &json["network"];
    assert_eq!(net["inputs"], 14, "{net}");
    let run = &net["runs"][0];
    assert_eq!(run["test_episodes"].as_array().expect("tests").len(), 4);
    assert!(run["test"]["success_rate"].as_f64().is_some(), "{run}");
    for r in json["results"].as_array().expect("results") {
        // |hinge − (−1)| of a door that can swing from 0 to −2 rad.
        for e in r["noise_free"].as_array().expect("episodes") {
            let d = e["final_distance"].as_f64().expect("distance");
            assert!((0.0..=1.0 + 1e-9).contains(&d), "{e}");
        }
    }
}

#[test]
fn pilqr_reaches_for_the_handle_on_the_reference_door_with_its_step_rule() {
    let tmp = tempfile::tempdir().expect("tmp");
    let base = [
        "--algo",
        "pilqr",
        "--task",
        "door_ref_v1",
        "--conditions",
        "thesis:0",
    ];
    let mut args = base.to_vec();
    args.extend(["--iterations", "5", "--samples", "8", "--run", "door"]);
    train(tmp.path(), &args).success();
    let h = history(&tmp.path().join("door"));
    let cost = |i: usize| h[i]["mean_cost"].as_f64().expect("cost");
    // The hook's reach terms fall first (143 → 83 over these five iterations, seed 0).
    assert!(cost(4) < 0.7 * cost(0), "cost {} -> {}", cost(0), cost(4));
    let rule = |run: &str| {
        let c = closedloop_data::Checkpoint::load_config(&tmp.path().join(run).join("final"))
            .expect("config");
        c["train"]["pilqr"]["step_rule"].clone()
    };
    // The reference door experiment's 'const' rule, unless the command line says otherwise.
    assert_eq!(rule("door"), "const");
    let mut args = base.to_vec();
    args.extend(["--iterations", "1", "--samples", "4", "--run", "res"]);
    args.extend(["--step-rule", "res-percent"]);
    train(tmp.path(), &args).success();
    assert_eq!(rule("res"), "res-percent");
}
