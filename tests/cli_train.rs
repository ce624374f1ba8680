//! `closedloop train traj` and `closedloop eval` end to end on the real MuJoCo tasks, at
//! tiny budgets: learning (the cost falls), resuming a killed run, MDGPS with a global
//! policy, checkpoints readable by `checkpoint inspect`, and clear errors on bad input.

use closedloop_e2e::{closedloop, train_traj as train, traj_history as history};
use predicates::prelude::*;
use predicates::str::contains;

#[test]
fn lqr_flm_learns_point_mass_reaching_and_eval_reads_the_checkpoint() {
    let tmp = tempfile::tempdir().expect("tmp");
    let args = [
        "--algo",
        "lqr",
        "--task",
        "point_mass_v1",
        "--iterations",
        "5",
        "--samples",
        "5",
        "--horizon",
        "50",
        "--run",
        "pm",
    ];
    train(tmp.path(), &args).success();
    let h = history(&tmp.path().join("pm"));
    assert_eq!(h.len(), 5);
    let first = h[0]["mean_cost"].as_f64().expect("cost");
    let last = h[4]["mean_cost"].as_f64().expect("cost");
    assert!(last < 0.6 * first, "cost {first} -> {last}");
    let final_dir = tmp.path().join("pm/final");
    closedloop()
        .args(["checkpoint", "inspect"])
        .arg(&final_dir)
        .assert()
        .success()
        .stdout(contains("local.0.K"));
    let json = tmp.path().join("eval.json");
    closedloop()
        .args(["eval", "--checkpoint"])
        .arg(&final_dir)
        .arg("--json")
        .arg(&json)
        .assert()
        .success()
        .stdout(contains("local_train"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).expect("eval json")).expect("json");
    let eval_cost = v["local_train"]["mean_cost"].as_f64().expect("cost");
    assert!(
        eval_cost < first,
        "noise-free cost {eval_cost} vs initial {first}"
    );
}

#[test]
fn a_killed_run_resumes_from_its_last_iteration() {
    let tmp = tempfile::tempdir().expect("tmp");
    let base = [
        "--algo",
        "pilqr",
        "--task",
        "point_mass_v1",
        "--samples",
        "4",
        "--horizon",
        "30",
        "--run",
        "r",
    ];
    train(tmp.path(), &[&base[..], &["--iterations", "2"]].concat()).success();
    // Without --resume an existing run is not clobbered.
    train(tmp.path(), &[&base[..], &["--iterations", "4"]].concat())
        .failure()
        .stderr(contains("--resume"));
    train(
        tmp.path(),
        &[&base[..], &["--iterations", "4", "--resume"]].concat(),
    )
    .success();
    let h = history(&tmp.path().join("r"));
    let its: Vec<u64> = h
        .iter()
        .map(|s| s["iteration"].as_u64().expect("it"))
        .collect();
    assert_eq!(its, [0, 1, 2, 3]);
    assert_eq!(h[3]["samples_total"].as_u64(), Some(16));
    // A line logged after the last saved state (a kill between the two) is not kept twice.
    let log = tmp.path().join("r/history.jsonl");
    let mut text = std::fs::read_to_string(&log).expect("history");
    text.push_str(&format!("{}\n", serde_json::json!({"iteration": 4})));
    std::fs::write(&log, text).expect("append");
    train(
        tmp.path(),
        &[&base[..], &["--iterations", "5", "--resume"]].concat(),
    )
    .success();
    let its: Vec<u64> = history(&tmp.path().join("r"))
        .iter()
        .map(|s| s["iteration"].as_u64().expect("it"))
        .collect();
    assert_eq!(its, [0, 1, 2, 3, 4]);
    // A resume with another algorithm, or of a run that does not exist, is refused.
    let mut lqr = base.to_vec();
    lqr[1] = "lqr";
    train(
        tmp.path(),
        &[&lqr[..], &["--iterations", "6", "--resume"]].concat(),
    )
    .failure()
    .stderr(contains("a resume keeps the run's algorithm"));
    train(
        tmp.path(),
        &[
            "--task",
            "point_mass_v1",
            "--run",
            "nope",
            "--iterations",
            "2",
            "--resume",
        ],
    )
    .failure()
    .stderr(contains("no state.json to continue"));
    assert!(!tmp.path().join("nope").exists());
}

#[test]
fn mdgps_trains_a_global_policy_that_eval_tests_on_new_instances() {
    let tmp = tempfile::tempdir().expect("tmp");
    let args = [
        "--algo",
        "lqr",
        "--mdgps",
        "--task",
        "point_mass_v1",
        "--conditions",
        "3",
        "--iterations",
        "3",
        "--samples",
        "4",
        "--horizon",
        "40",
        "--run",
        "m",
    ];
    train(tmp.path(), &args).success();
    let h = history(&tmp.path().join("m"));
    assert!(
        h.iter()
            .all(|s| s["policy_loss"].as_f64().is_some_and(f64::is_finite))
    );
    closedloop()
        .args(["eval", "--episodes", "6", "--checkpoint"])
        .arg(tmp.path().join("m/final"))
        .assert()
        .success()
        .stdout(contains("global_test").and(contains("global_train")));
}

#[test]
fn global_policy_sampling_runs_pi2_on_fresh_instances() {
    let tmp = tempfile::tempdir().expect("tmp");
    let args = [
        "--algo",
        "pi2",
        "--global-sampling",
        "--task",
        "point_mass_v1",
        "--conditions",
        "2",
        "--iterations",
        "2",
        "--samples",
        "6",
        "--horizon",
        "30",
        "--run",
        "g",
    ];
    train(tmp.path(), &args).success();
    assert_eq!(history(&tmp.path().join("g")).len(), 2);
}

#[test]
fn bad_training_requests_are_clear_errors() {
    let tmp = tempfile::tempdir().expect("tmp");
    train(
        tmp.path(),
        &["--task", "reacher_v1", "--conditions", "thesis"],
    )
    .failure()
    .stderr(contains("no hand-placed conditions"));
    train(
        tmp.path(),
        &["--algo", "lqr", "--global-sampling", "--run", "x"],
    )
    .failure()
    .stderr(contains("PI2"));
    train(tmp.path(), &["--samples", "1", "--run", "y"])
        .failure()
        .stderr(contains("at least 2"));
    for run in ["x", "y"] {
        assert!(
            !tmp.path().join(run).exists(),
            "run folder {run} left behind"
        );
    }
    closedloop()
        .args(["eval", "--checkpoint", "/nonexistent/final"])
        .assert()
        .failure()
        .stderr(contains("nonexistent"));
}
