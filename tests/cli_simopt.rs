//! `closedloop simopt` and `closedloop randomize` on tiny settings: the run folders hold what
//! their docs promise, and bad requests fail with one clear line before any work.

use closedloop_e2e::closedloop;
use predicates::str::contains;

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("read")).expect("json")
}

#[test]
fn simopt_writes_distributions_policies_real_rollouts_and_plots() {
    let tmp = tempfile::tempdir().expect("tmp");
    closedloop()
        .args([
            "--quiet",
            "simopt",
            "--reality",
            "drawer_v1",
            "--reality-override",
            "body.pos:cabinet=0.1,0.85,0",
            "--init-std",
            "0.05",
            "--iterations",
            "2",
            "--rl-first",
            "2",
            "--rl-warm",
            "1",
            "--updates",
            "2",
            "--samples",
            "8",
            "--real-episodes",
            "1",
            "--agents",
            "4",
            "--run",
            "so",
            "--checkpoints",
        ])
        .arg(tmp.path())
        .assert()
        .success();
    let run = tmp.path().join("so");
    let lines = std::fs::read_to_string(run.join("iterations.jsonl")).expect("jsonl");
    let records: Vec<serde_json::Value> = lines
        .lines()
        .map(|l| serde_json::from_str(l).expect("record"))
        .collect();
    assert_eq!(records.len(), 2);
    assert_eq!(records[0]["rl_iterations"], 2);
    assert_eq!(records[1]["rl_iterations"], 1);
    assert_eq!(records[0]["updates"].as_array().expect("updates").len(), 2);
    assert!(records[0]["real_success"].is_number());
    for i in 0..2 {
        let d = json(&run.join(format!("distribution-{i}.json")));
        assert_eq!(d["mean"].as_array().expect("mean").len(), 1);
        let real = json(&run.join(format!("real-{i}.json")));
        assert_eq!(real[0]["observations"].as_array().expect("obs").len(), 101);
        assert!(run.join(format!("policy-{i}/model.safetensors")).is_file());
        let sim = json(&run.join(format!("sim-{i}.json")));
        assert_eq!(sim[0]["observations"].as_array().expect("obs").len(), 101);
    }
    for png in ["distribution.png", "discrepancy.png"] {
        assert_eq!(&std::fs::read(run.join(png)).expect("png")[..4], b"\x89PNG");
    }
    assert!(json(&run.join("summary.json"))["final"]["cov"].is_array());
}

#[test]
fn randomize_trains_and_evaluates_on_nominal_and_randomised_scenes() {
    let tmp = tempfile::tempdir().expect("tmp");
    closedloop()
        .args([
            "--quiet",
            "randomize",
            "--std",
            "0.05",
            "--iterations",
            "2",
            "--agents",
            "4",
            "--eval-episodes",
            "2",
            "--run",
            "dr",
            "--checkpoints",
        ])
        .arg(tmp.path())
        .assert()
        .success();
    let run = tmp.path().join("dr");
    let eval = json(&run.join("eval.json"));
    assert_eq!(eval["nominal"]["episodes"], 2);
    assert_eq!(eval["randomized"]["episodes"], 2);
    assert!(run.join("final/model.safetensors").is_file());
    assert_eq!(
        std::fs::read_to_string(run.join("metrics.jsonl"))
            .expect("m")
            .lines()
            .count(),
        2
    );
}

#[test]
fn bad_simopt_requests_fail_clearly() {
    let tmp = tempfile::tempdir().expect("tmp");
    let base = [
        "--quiet",
        "simopt",
        "--reality",
        "drawer_v1",
        "--checkpoints",
    ];
    let cases: [(&[&str], &str); 4] = [
        (&["--init-mean", "0.9"], "outside its valid range"),
        (&["--mode", "sideways"], "closed-loop or open-loop"),
        (&["--params", "no-such-file.json"], "not a preset"),
        (&["--reality-override", "joint.damping:nope=1"], "nope"),
    ];
    for (extra, msg) in cases {
        closedloop()
            .args(base)
            .arg(tmp.path())
            .args(extra)
            .assert()
            .failure()
            .stderr(contains(msg));
    }
    assert!(
        std::fs::read_dir(tmp.path()).expect("dir").next().is_none(),
        "no run folder written"
    );
}

#[test]
fn simopt_on_swing_peg_uses_its_presets() {
    let tmp = tempfile::tempdir().expect("tmp");
    closedloop()
        .args([
            "--quiet",
            "simopt",
            "--task",
            "swing_peg_v1",
            "--reality",
            "swing_peg_v1",
            "--reality-override",
            "actuator.gain:joint2=12",
            "--params",
            "robot-and-rope",
            "--iterations",
            "1",
            "--rl-first",
            "1",
            "--updates",
            "1",
            "--samples",
            "4",
            "--real-episodes",
            "1",
            "--agents",
            "2",
            "--run",
            "peg",
            "--checkpoints",
        ])
        .arg(tmp.path())
        .assert()
        .success();
    let run = tmp.path().join("peg");
    let d = json(&run.join("distribution-0.json"));
    assert_eq!(d["mean"].as_array().expect("mean").len(), 10);
    let real = json(&run.join("real-0.json"));
    // Table A.4's observed set: 7 joint angles, the peg's position and its velocity.
    assert_eq!(
        real[0]["observations"][0].as_array().expect("obs").len(),
        13
    );
}

#[test]
fn a_killed_simopt_run_resumes_to_the_same_result() {
    let tmp = tempfile::tempdir().expect("tmp");
    let args = |run: &str, iterations: &str| -> Vec<String> {
        [
            "--quiet",
            "--seed",
            "2",
            "simopt",
            "--reality",
            "drawer_v1",
            "--reality-override",
            "body.pos:cabinet=0.1,0.85,0",
            "--init-std",
            "0.05",
            "--iterations",
            iterations,
            "--rl-first",
            "2",
            "--rl-warm",
            "1",
            "--updates",
            "2",
            "--samples",
            "8",
            "--real-episodes",
            "1",
            "--agents",
            "4",
            "--run",
            run,
            "--checkpoints",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([tmp.path().display().to_string()])
        .collect()
    };
    closedloop().args(args("straight", "3")).assert().success();
    // Killed once its first iteration is recorded; the resume redoes what was lost.
    let log = tmp.path().join("killed/iterations.jsonl");
    closedloop_e2e::kill_after_lines(args("killed", "3"), &log, 1, 300, 20);
    assert!(
        !tmp.path().join("killed/summary.json").exists(),
        "killed before the end"
    );
    let mut resume = args("killed", "3");
    resume.push("--resume".into());
    closedloop().args(&resume).assert().success();
    let read = |f: &str| std::fs::read(tmp.path().join(f)).expect(f);
    assert_eq!(
        read("straight/iterations.jsonl"),
        read("killed/iterations.jsonl")
    );
    assert_eq!(read("straight/summary.json"), read("killed/summary.json"));
    assert!(
        read("straight/policy-2/model.safetensors") == read("killed/policy-2/model.safetensors")
    );
    // Other settings, or a run that does not exist, are refused.
    let mut other = resume.clone();
    let at = other
        .iter()
        .position(|a| a == "--samples")
        .expect("samples")
        + 1;
    other[at] = "9".into();
    closedloop().args(&other).assert().code(1).stderr(contains(
        "samples_per_update: the run has 8, this command 9",
    ));
    let mut missing = args("nothing-here", "3");
    missing.push("--resume".into());
    closedloop()
        .args(&missing)
        .assert()
        .code(1)
        .stderr(contains("no run folder"));
}
