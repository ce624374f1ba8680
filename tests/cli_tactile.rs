//! The chapter-4 pipeline from the command line at a size that only checks the plumbing:
//! `tactile collect` → `features` → `train-predictor` → `train-regrasp` → `train-general`
//! → `eval`, the `table4.1-regrasp` experiment (either policy input) at its tiny budget,
//! and the bad inputs — an unknown object, an object missing from the dataset, a stored
//! dictionary of another patch size, more folds than grasps, a policy input the features
//! cannot give.

use closedloop_e2e::closedloop;
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;
use std::path::Path;

fn collect(root: &Path) {
    closedloop()
        .args([
            "-q",
            "--seed",
            "1",
            "tactile",
            "collect",
            "--objects",
            "cylinder,box",
        ])
        .args(["--trials", "10", "--threads", "2", "--out"])
        .arg(root.join("grasps"))
        .assert()
        .success();
}

#[test]
fn grasps_features_predictor_regrasp_general_and_evaluation() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path();
    collect(root);
    closedloop()
        .args(["dataset", "validate"])
        .arg(root.join("grasps"))
        .assert()
        .success();
    closedloop()
        .args([
            "tactile",
            "features",
            "--atoms",
            "8",
            "--iterations",
            "2",
            "--dataset",
        ])
        .arg(root.join("grasps"))
        .arg("--out")
        .arg(root.join("features.json"))
        .assert()
        .success()
        .stdout(contains("dictionary of 8 codewords on 20 grasps"));
    let predictor = |object: &str, components: &str, out: &str| {
        closedloop()
            .args([
                "tactile",
                "train-predictor",
                "--folds",
                "2",
                "--object",
                object,
            ])
            .args(["--components", components, "--dataset"])
            .arg(root.join("grasps"))
            .arg("--features")
            .arg(root.join("features.json"))
            .arg("--out")
            .arg(root.join(out))
            .assert()
    };
    predictor("cylinder", "3", "pred-cyl")
        .success()
        .stdout(contains("2-fold CV accuracy"));
    predictor("cylinder,box", "4", "pred-shared").success();
    closedloop()
        .args([
            "-q",
            "tactile",
            "train-regrasp",
            "--updates",
            "1",
            "--samples",
            "3",
        ])
        .arg("--predictor")
        .arg(root.join("pred-cyl/predictor.json"))
        .arg("--out")
        .arg(root.join("regrasp-cyl"))
        .assert()
        .success();
    let policy: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("regrasp-cyl/policy.json")).expect("policy"),
    )
    .expect("json");
    assert_eq!(policy["kind"], "linear");
    assert_eq!(
        policy["policy"]["weights"].as_array().map(Vec::len),
        Some(18)
    );
    assert_eq!(policy["mean_reward"].as_array().map(Vec::len), Some(2));
    closedloop()
        .args(["-q", "tactile", "train-general", "--dataset"])
        .arg(root.join("grasps"))
        .arg("--policies")
        .arg(root.join("regrasp-cyl/policy.json"))
        .arg("--shared")
        .arg(root.join("pred-shared/predictor.json"))
        .arg("--out")
        .arg(root.join("general"))
        .assert()
        .failure()
        .stderr(contains("at least 10 are needed"));
    closedloop()
        .args([
            "tactile",
            "eval",
            "--object",
            "cylinder",
            "--trials",
            "2",
            "--regrasps",
            "2",
        ])
        .arg("--predictor")
        .arg(root.join("pred-cyl/predictor.json"))
        .arg("--policy")
        .arg(root.join("regrasp-cyl/policy.json"))
        .assert()
        .success()
        .stdout(contains("cylinder: no regrasp").and(contains("within 1:")));
}

#[test]
fn bad_tactile_inputs_are_refused_with_their_reason() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path();
    closedloop()
        .args([
            "tactile",
            "collect",
            "--objects",
            "teapot",
            "--trials",
            "1",
            "--out",
        ])
        .arg(root.join("x"))
        .assert()
        .failure()
        .stderr(contains("unknown object 'teapot'"));
    collect(root);
    let grasps = root.join("grasps");
    let predictor = |extra: &[&str]| {
        closedloop()
            .args(["tactile", "train-predictor", "--dataset"])
            .arg(&grasps)
            .arg("--out")
            .arg(root.join("p"))
            .args(extra)
            .assert()
            .failure()
    };
    predictor(&["--object", "ball"]).stderr(contains("no grasps of the ball"));
    // More folds than grasps: a fold would test nothing.
    predictor(&["--object", "cylinder", "--folds", "11"])
        .stderr(contains("degenerate fold").and(contains("cannot fill 11 folds")));
    closedloop()
        .args([
            "-q",
            "tactile",
            "features",
            "--atoms",
            "4",
            "--iterations",
            "1",
        ])
        .arg("--dataset")
        .arg(&grasps)
        .arg("--out")
        .arg(root.join("f.json"))
        .assert()
        .success();
    let mut f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("f.json")).expect("f"))
            .expect("json");
    // Settings for 2 × 2 patches over a dictionary of 3 × 3 codewords.
    f["config"]["sthmp"]["patch"] = serde_json::json!(2);
    std::fs::write(root.join("f4.json"), f.to_string()).expect("write");
    let f4 = root.join("f4.json").display().to_string();
    predictor(&["--object", "cylinder", "--features", &f4])
        .stderr(contains("codewords have 9 values but the patches have 4"));
    // The `state` policy input reads the pooled force-torque / finger angles, which
    // tactile-only features do not have.
    let f = root.join("f.json").display().to_string();
    predictor(&[
        "--object",
        "cylinder",
        "--features",
        &f,
        "--policy-input",
        "state",
    ])
    .stderr(contains("non-tactile signals"));
    predictor(&["--object", "cylinder", "--policy-input", "tactile"])
        .stderr(contains("unknown --policy-input \"tactile\""));
}

#[test]
fn table4_1_regrasp_runs_at_the_tiny_budget_with_either_policy_input() {
    for (name, input) in [
        ("table4.1-regrasp", "whole descriptor"),
        ("table4.1-regrasp-state", "finger-angle part"),
    ] {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("t41");
        closedloop()
            .args(["--quiet", "experiment", name, "--budget", "tiny", "--out"])
            .arg(&out)
            .assert()
            .success();
        let md = std::fs::read_to_string(out.join("report.md")).expect("report");
        for s in [
            "Sec. 4.5.1",
            "Table 4.1",
            "fig4_4_reps.png",
            "cylinder",
            "novel",
            input,
        ] {
            assert!(md.contains(s), "{s} missing from the report of {name}");
        }
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
                .expect("valid json");
        assert_eq!(json["budget"], "tiny");
        assert_eq!(json["experiment"], name);
        assert_eq!(json["outcome"]["trials"], 48);
        assert_eq!(
            &std::fs::read(out.join("fig4_4_reps.png")).expect("png")[..4],
            b"\x89PNG"
        );
    }
}
