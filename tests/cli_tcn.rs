//! The TCN commands end to end on a tiny budget: `dataset multiview` writes three LeRobot
//! datasets that validate, `train tcn` trains a multi-view TCN and writes both selected
//! checkpoints, `eval tcn` measures it and a baseline; and the bad inputs (an
//! embedding checkpoint of another size, a dataset without the labels an evaluation needs,
//! an impossible loss/view combination), each one clear line.

use closedloop_e2e::closedloop;
use predicates::prelude::*;
use predicates::str::contains;

#[test]
fn multiview_data_training_and_evaluation_run_and_refuse_bad_input() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = |s: &str| tmp.path().join(s);
    closedloop()
        .args([
            "--quiet",
            "dataset",
            "multiview",
            "--budget",
            "tiny",
            "--size",
            "96x96",
        ])
        .args(["--stride", "5", "--out"])
        .arg(p("data"))
        .assert()
        .success();
    for split in ["train", "val", "test"] {
        closedloop()
            .args(["dataset", "validate"])
            .arg(p(&format!("data/{split}")))
            .assert()
            .success()
            .stdout(contains("episodes"));
        assert!(p(&format!("data/{split}/meta/tcn.json")).exists());
    }
    closedloop()
        .args([
            "--quiet",
            "train",
            "tcn",
            "--steps",
            "2",
            "--batch",
            "4",
            "--eval-every",
            "1",
            "--batch-sequences",
            "2",
        ])
        .args(["--run", "mv", "--checkpoints"])
        .arg(p("runs"))
        .arg("--train")
        .arg(p("data/train"))
        .arg("--val")
        .arg(p("data/val"))
        .assert()
        .success();
    for sel in ["best_loss", "best_classification"] {
        assert!(p(&format!("runs/mv/{sel}/model.safetensors")).exists());
    }
    assert!(p("runs/mv/training.png").exists());
    closedloop()
        .args(["eval", "tcn", "--checkpoint"])
        .arg(p("runs/mv/best_loss"))
        .arg("--data")
        .arg(p("data/test"))
        .arg("--json")
        .arg(p("eval.json"))
        .arg("--plots")
        .arg(p("plots"))
        .assert()
        .success()
        .stdout(contains("alignment error").and(contains("recipient_has_beads")));
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("eval.json")).expect("json")).expect("parse");
    let e = report["alignment_error"].as_f64().expect("alignment");
    assert!((0.0..=1.0).contains(&e), "{e}");
    assert!(p("plots/pca_by_view.png").exists() && p("plots/neighbours.png").exists());
    // The batch-norm diagnosis: each view normalised with its own statistics.
    closedloop()
        .args(["eval", "tcn", "--batch-stats", "--checkpoint"])
        .arg(p("runs/mv/best_loss"))
        .arg("--data")
        .arg(p("data/test"))
        .arg("--json")
        .arg(p("eval_bs.json"))
        .assert()
        .success();
    let bs: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("eval_bs.json")).expect("json")).expect("parse");
    assert!(
        bs["alignment_error"]
            .as_f64()
            .is_some_and(|e| (0.0..=1.0).contains(&e))
    );
    // Per-frame statistics (instance normalisation), and not both at once.
    closedloop()
        .args(["eval", "tcn", "--frame-stats", "--checkpoint"])
        .arg(p("runs/mv/best_loss"))
        .arg("--data")
        .arg(p("data/test"))
        .assert()
        .success()
        .stdout(contains("alignment error"));
    closedloop()
        .args([
            "eval",
            "tcn",
            "--frame-stats",
            "--batch-stats",
            "--checkpoint",
        ])
        .arg(p("runs/mv/best_loss"))
        .arg("--data")
        .arg(p("data/test"))
        .assert()
        .failure()
        .stderr(contains("cannot be used with"));
    closedloop()
        .args(["eval", "tcn", "--baseline", "random", "--data"])
        .arg(p("data/test"))
        .assert()
        .success()
        .stdout(contains("classification error"));
    // Bad input.
    closedloop()
        .args(["eval", "tcn", "--embedding", "16", "--checkpoint"])
        .arg(p("runs/mv/best_loss"))
        .arg("--data")
        .arg(p("data/test"))
        .assert()
        .failure()
        .stderr(contains("32 dimensions, 16 were expected"));
    closedloop()
        .args([
            "train", "tcn", "--views", "single", "--loss", "npairs", "--train",
        ])
        .arg(p("data/train"))
        .arg("--val")
        .arg(p("data/val"))
        .assert()
        .failure()
        .stderr(contains("single-view takes triplet"));
    // A plain recorded dataset: one camera, no labels, no key frames.
    closedloop()
        .args([
            "--quiet",
            "dataset",
            "record",
            "--scene",
            "reacher_v1",
            "--episodes",
            "2",
        ])
        .args(["--camera", "top", "--size", "96x96", "--out"])
        .arg(p("plain"))
        .assert()
        .success();
    closedloop()
        .args(["eval", "tcn", "--baseline", "pixels", "--data"])
        .arg(p("plain"))
        .assert()
        .failure()
        .stderr(contains("neither key frames nor attribute labels"));
    closedloop()
        .args(["train", "tcn", "--steps", "1", "--checkpoints"])
        .arg(p("runs"))
        .arg("--train")
        .arg(p("plain"))
        .arg("--val")
        .arg(p("plain"))
        .assert()
        .failure()
        .stderr(contains("at least two views"));
    killed_runs_resume_to_the_same_result(&p("data"), &p("resume"));
}

/// `train tcn` SIGKILLed after its second validation and resumed ends with the same
/// validation points and selected nets as the run that was not killed.
fn killed_runs_resume_to_the_same_result(data: &std::path::Path, runs: &std::path::Path) {
    let args = |run: &str| -> Vec<std::ffi::OsString> {
        let mut v: Vec<std::ffi::OsString> = [
            "-q",
            "--seed",
            "3",
            "train",
            "tcn",
            "--steps",
            "6",
            "--batch",
            "4",
            "--eval-every",
            "1",
            "--run",
            run,
            "--checkpoints",
        ]
        .iter()
        .map(|s| s.into())
        .collect();
        v.push(runs.into());
        v.extend(["--train".into(), data.join("train").into()]);
        v.extend(["--val".into(), data.join("val").into()]);
        v
    };
    closedloop().args(args("straight")).assert().success();
    let log = runs.join("killed/metrics.jsonl");
    closedloop_e2e::kill_after_lines(args("killed"), &log, 2, 300, 20);
    assert!(
        !runs.join("killed/best_loss").exists(),
        "killed before the end"
    );
    let mut resume = args("killed");
    resume.push("--resume".into());
    closedloop().args(&resume).assert().success();
    let read = |f: &str| std::fs::read(runs.join(f)).expect(f);
    assert_eq!(read("straight/metrics.jsonl"), read("killed/metrics.jsonl"));
    assert_eq!(
        read("straight/metrics.jsonl")
            .iter()
            .filter(|b| **b == b'\n')
            .count(),
        6
    );
    for sel in ["best_loss", "best_classification"] {
        let f = format!("{sel}/model.safetensors");
        assert!(
            read(&format!("straight/{f}")) == read(&format!("killed/{f}")),
            "{sel}"
        );
    }
    // Bad resumes: other settings, a run that does not exist.
    let mut other = resume.clone();
    let at = other.iter().position(|a| a == "--batch").expect("--batch") + 1;
    other[at] = "8".into();
    closedloop()
        .args(&other)
        .assert()
        .code(1)
        .stderr(contains("batch: the run has 4, this command 8"));
    let mut missing = resume.clone();
    let at = missing.iter().position(|a| a == "--run").expect("--run") + 1;
    missing[at] = "nothing-here".into();
    closedloop()
        .args(&missing)
        .assert()
        .code(1)
        .stderr(contains("there is no run folder"));
}
