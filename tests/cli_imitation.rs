//! The chapter-6 pipeline from the command line on the two-target reacher, at a size
//! that only checks the plumbing: `train expert` per target, `demos`, `train
//! intention-gan` and `train gail`, `eval imitation`; and the bad inputs — demonstrations
//! of another task, a latent that does not parse, a latent given to GAIL, a
//! discriminator of other widths or of another kind, an expert checkpoint handed to `eval
//! imitation`.

use closedloop_e2e::closedloop;
use predicates::prelude::PredicateBooleanExt;
use predicates::str::contains;
use std::path::Path;

fn expert(root: &Path, skill: &str) {
    closedloop()
        .args(["-q", "train", "expert", "--targets", "2", "--skill", skill])
        .args([
            "--iterations",
            "2",
            "--agents",
            "2",
            "--steps",
            "50",
            "--checkpoints",
        ])
        .arg(root)
        .assert()
        .success();
}

fn gan(root: &Path, what: &str, extra: &[&str]) -> assert_cmd::assert::Assert {
    closedloop()
        .args(["-q", "train", what, "--demos"])
        .arg(root.join("demos"))
        .args([
            "--iterations",
            "2",
            "--agents",
            "2",
            "--steps",
            "50",
            "--checkpoints",
        ])
        .arg(root)
        .args(extra)
        .assert()
}

#[test]
fn experts_demos_intention_gan_and_evaluation() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path();
    expert(root, "0");
    expert(root, "1");
    let experts = format!(
        "{},{}",
        root.join("expert-reacher2-0/final").display(),
        root.join("expert-reacher2-1/final").display()
    );
    closedloop()
        .args([
            "-q",
            "demos",
            "--targets",
            "2",
            "--episodes",
            "2",
            "--experts",
            &experts,
        ])
        .arg("--out")
        .arg(root.join("demos"))
        .assert()
        .success();
    let ds = closedloop_data::Dataset::open(&root.join("demos")).expect("dataset");
    assert_eq!(ds.num_frames(), 200, "2 experts × 2 episodes × 50 steps");
    let skills = ds
        .column("demo.skill")
        .and_then(|c| c.ints())
        .expect("skills");
    assert!(skills.contains(&0) && skills.contains(&1));
    assert_ne!(&skills[..100], &[0; 100][..], "pairs are shuffled");

    gan(root, "intention-gan", &["--latent", "categorical:2"]).success();
    let run = root.join("intention-gan-reacher2");
    let lines = std::fs::read_to_string(run.join("metrics.jsonl")).expect("metrics");
    assert_eq!(lines.lines().count(), 2);
    let first: serde_json::Value =
        serde_json::from_str(lines.lines().next().expect("line")).expect("json");
    assert!(first["discriminator"]["expert_accuracy"].is_number());
    assert!(first["predictor_loss"].is_number());
    let json = root.join("eval.json");
    closedloop()
        .args(["eval", "imitation", "--episodes", "2", "--checkpoint"])
        .arg(run.join("final"))
        .arg("--json")
        .arg(&json)
        .assert()
        .success()
        .stdout(
            contains("targets covered")
                .and(contains("per test reset"))
                .and(contains("mutual information")),
        );
    let out: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("parse");
    assert_eq!(out["rollouts"].as_array().map(Vec::len), Some(2));

    gan(root, "gail", &["--generator", "trpo"]).success();
    assert!(root.join("gail-reacher2/final/imitation.json").exists());
    // A later run starts from the saved discriminator.
    let judge = root.join("gail-reacher2/discriminator");
    let judge_arg = judge.to_str().expect("utf-8 path");
    gan(
        root,
        "gail",
        &["--discriminator", judge_arg, "--run", "warm"],
    )
    .success();
    assert!(root.join("warm/discriminator/model.safetensors").exists());
    killed_runs_resume_to_the_same_result(root);

    // Bad input: each refused with its reason.
    gan(
        root,
        "intention-gan",
        &["--latent", "categorical:0", "--run", "x"],
    )
    .failure()
    .stderr(contains("categorical:0").and(contains("at least one value")));
    gan(root, "intention-gan", &["--run", "x"])
        .failure()
        .stderr(contains("needs --latent"));
    gan(root, "gail", &["--latent", "categorical:2", "--run", "x"])
        .failure()
        .stderr(contains("gail has no latent"));
    gan(
        root,
        "intention-gan",
        &["--latent", "categorical:4", "--targets", "4", "--run", "x"],
    )
    .failure()
    .stderr(contains("14 dimensions").and(contains("22")));
    // A discriminator of the 2-target task for the 4-target one (refused before the
    // demonstrations are read); a generator checkpoint given as a discriminator.
    gan(
        root,
        "gail",
        &["--targets", "4", "--discriminator", judge_arg, "--run", "x"],
    )
    .failure()
    .stderr(contains("judges 14-dimensional states").and(contains("the task has 22")));
    gan(
        root,
        "gail",
        &[
            "--discriminator",
            root.join("gail-reacher2/final").to_str().expect("utf-8"),
            "--run",
            "x",
        ],
    )
    .failure()
    .stderr(contains("not a discriminator checkpoint"));
    closedloop()
        .args(["eval", "imitation", "--checkpoint"])
        .arg(root.join("expert-reacher2-0/final"))
        .assert()
        .failure()
        .stderr(contains("not a generator checkpoint"));
    closedloop()
        .args(["-q", "demos", "--targets", "2", "--experts"])
        .arg(root.join("expert-reacher2-0/final"))
        .arg("--out")
        .arg(root.join("d2"))
        .assert()
        .failure()
        .stderr(contains("1 expert(s) for a task of 2 skills"));
}

/// The same pipeline on the Walker-2D: three experts (run forward, run backward, jump),
/// their demonstrations, an intention GAN with three intentions and the log D reward,
/// and its evaluation under each skill's reward; a fourth skill and a walker expert
/// handed to the reacher are refused.
#[test]
fn walker_experts_demos_intention_gan_and_evaluation() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path();
    let tiny = ["--iterations", "1", "--agents", "2", "--steps", "32"];
    for skill in ["0", "1", "2"] {
        closedloop()
            .args([
                "-q", "train", "expert", "--task", "walker", "--skill", skill,
            ])
            .args(tiny)
            .arg("--checkpoints")
            .arg(root)
            .assert()
            .success();
    }
    closedloop()
        .args(["train", "expert", "--task", "walker", "--skill", "3"])
        .args(tiny)
        .arg("--checkpoints")
        .arg(root)
        .assert()
        .failure()
        .stderr(contains("skill 3 of the walker"));
    let experts: Vec<String> = (0..3)
        .map(|j| {
            root.join(format!("expert-walker2d-{j}/final"))
                .display()
                .to_string()
        })
        .collect();
    closedloop()
        .args([
            "-q",
            "demos",
            "--task",
            "walker",
            "--episodes",
            "1",
            "--experts",
        ])
        .arg(experts.join(","))
        .arg("--out")
        .arg(root.join("walker-demos"))
        .assert()
        .success();
    let ds = closedloop_data::Dataset::open(&root.join("walker-demos")).expect("dataset");
    let skills = ds
        .column("demo.skill")
        .and_then(|c| c.ints())
        .expect("skills");
    assert!((0..3).all(|j| skills.contains(&j)), "one episode per skill");
    closedloop()
        .args([
            "-q",
            "train",
            "intention-gan",
            "--task",
            "walker",
            "--demos",
        ])
        .arg(root.join("walker-demos"))
        .args(["--latent", "categorical:3", "--reward-term", "log-d"])
        .args(tiny)
        .arg("--checkpoints")
        .arg(root)
        .assert()
        .success();
    let run = root.join("intention-gan-walker2d");
    let side = std::fs::read_to_string(run.join("final/imitation.json")).expect("side file");
    assert!(side.contains("\"log_d\""), "{side}");
    closedloop()
        .args(["eval", "imitation", "--episodes", "1", "--checkpoint"])
        .arg(run.join("final"))
        .assert()
        .success()
        .stdout(
            contains("walker2d with a categorical:3 latent")
                .and(contains("skills covered"))
                .and(contains("mean return under each skill's reward")),
        );
    // A walker expert (17 observations) for the 1-target reacher (10).
    closedloop()
        .args([
            "-q",
            "demos",
            "--targets",
            "1",
            "--episodes",
            "1",
            "--experts",
        ])
        .arg(&experts[0])
        .arg("--out")
        .arg(root.join("wrong"))
        .assert()
        .failure()
        .stderr(contains("17 observations"));
}

#[test]
fn gripper_experts_from_their_own_starts_demos_and_intention_gan() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path();
    let tiny = ["--iterations", "1", "--agents", "2", "--steps", "32"];
    for skill in ["0", "1"] {
        closedloop()
            .args(["train", "expert", "--task", "gripper", "--skill", skill])
            .args(tiny)
            .arg("--checkpoints")
            .arg(root)
            .assert()
            .success()
            .stdout(contains("achieves it in"));
    }
    let experts: Vec<String> = (0..2)
        .map(|j| {
            root.join(format!("expert-gripper_pusher-{j}/final"))
                .display()
                .to_string()
        })
        .collect();
    closedloop()
        .args([
            "-q",
            "demos",
            "--task",
            "gripper",
            "--episodes",
            "1",
            "--experts",
        ])
        .arg(experts.join(","))
        .arg("--out")
        .arg(root.join("gripper-demos"))
        .assert()
        .success();
    let ds = closedloop_data::Dataset::open(&root.join("gripper-demos")).expect("dataset");
    assert_eq!(ds.num_frames(), 200, "one 100-step episode per skill");
    closedloop()
        .args([
            "-q",
            "train",
            "intention-gan",
            "--task",
            "gripper",
            "--latent",
            "categorical:2",
            "--demos",
        ])
        .arg(root.join("gripper-demos"))
        .args(tiny)
        .arg("--checkpoints")
        .arg(root)
        .assert()
        .success();
    closedloop()
        .args(["eval", "imitation", "--episodes", "1", "--checkpoint"])
        .arg(root.join("intention-gan-gripper_pusher/final"))
        .assert()
        .success()
        .stdout(
            contains("gripper_pusher with a categorical:2 latent").and(contains("skills covered")),
        );
}

/// `train intention-gan` SIGKILLed after its third iteration and resumed logs the same
/// diagnostics (timings aside) and ends with byte-identical generator and judge weights.
fn killed_runs_resume_to_the_same_result(root: &Path) {
    let args = |run: &str| -> Vec<std::ffi::OsString> {
        let mut v: Vec<std::ffi::OsString> = [
            "-q",
            "--seed",
            "5",
            "train",
            "intention-gan",
            "--latent",
            "categorical:2",
            "--iterations",
            "12",
            "--agents",
            "2",
            "--steps",
            "50",
            "--run",
            run,
            "--demos",
        ]
        .iter()
        .map(|s| s.into())
        .collect();
        v.push(root.join("demos").into());
        v.extend(["--checkpoints".into(), root.into()]);
        v
    };
    closedloop().args(args("ig-straight")).assert().success();
    let log = root.join("ig-killed/metrics.jsonl");
    closedloop_e2e::kill_after_lines(args("ig-killed"), &log, 3, 300, 2);
    assert!(
        !root.join("ig-killed/final").exists(),
        "killed before the end"
    );
    let mut resume = args("ig-killed");
    resume.push("--resume".into());
    closedloop().args(&resume).assert().success();
    let lines = |run: &str| -> Vec<serde_json::Value> {
        std::fs::read_to_string(root.join(run).join("metrics.jsonl"))
            .expect("metrics")
            .lines()
            .map(|l| {
                let mut v: serde_json::Value = serde_json::from_str(l).expect("json");
                for timing in ["generator_seconds", "judges_seconds"] {
                    v.as_object_mut().expect("object").remove(timing);
                }
                v
            })
            .collect()
    };
    assert_eq!(lines("ig-straight").len(), 12);
    assert_eq!(lines("ig-straight"), lines("ig-killed"));
    for f in ["final/model.safetensors", "discriminator/model.safetensors"] {
        let read = |run: &str| std::fs::read(root.join(run).join(f)).expect(f);
        assert!(read("ig-straight") == read("ig-killed"), "{f}");
    }
    let mut other = resume.clone();
    let at = other
        .iter()
        .position(|a| a == "--agents")
        .expect("--agents")
        + 1;
    other[at] = "3".into();
    closedloop()
        .args(&other)
        .assert()
        .code(1)
        .stderr(contains("agents: the run has 2, this command 3"));
}
