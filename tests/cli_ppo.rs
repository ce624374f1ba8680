//! `train ppo`, `eval` on its checkpoint, `checkpoint export`, and their bad-input errors.

use closedloop_e2e::{closedloop, entries};
use predicates::str::contains;

fn train(root: &std::path::Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    closedloop()
        .args([
            "-q",
            "--seed",
            "2",
            "train",
            "ppo",
            "--task",
            "point_mass_v1",
        ])
        .args([
            "--iterations",
            "2",
            "--agents",
            "2",
            "--steps",
            "50",
            "--epochs",
            "2",
        ])
        .args(["--eval-episodes", "2", "--run", "tiny", "--checkpoints"])
        .arg(root)
        .args(extra)
        .assert()
}

#[test]
fn train_eval_export_round_trip() {
    let root = tempfile::tempdir().expect("tempdir");
    train(root.path(), &["--target-kl", "0"]).success();
    let run = root.path().join("tiny");
    let c = closedloop_data::Checkpoint::load(&run.join("final")).expect("checkpoint");
    assert!(
        c.config["train"]["target_kl"].is_null(),
        "--target-kl 0 turns the stop off"
    );
    assert_eq!(
        entries(&run),
        ["final", "latest", "metrics.jsonl", "state", "training.png"]
    );
    let lines = std::fs::read_to_string(run.join("metrics.jsonl")).expect("metrics");
    assert_eq!(lines.lines().count(), 2);
    let first: serde_json::Value =
        serde_json::from_str(lines.lines().next().expect("line")).expect("json");
    assert!(first["approx_kl"].is_number() && first["env_steps"] == 100);

    let json = root.path().join("eval.json");
    closedloop()
        .args(["-q", "eval", "--episodes", "3", "--checkpoint"])
        .arg(run.join("final"))
        .arg("--json")
        .arg(&json)
        .assert()
        .success();
    let e: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("eval json")).expect("json");
    assert_eq!(e["episodes"], 3);
    assert!(e["mean_return"].as_f64().expect("mean").is_finite());
    // Every episode carries the task's headline distance; the summary is their mean.
    let per = e["per_episode"].as_array().expect("per_episode");
    let d: Vec<f64> = per
        .iter()
        .map(|p| p["final_distance"].as_f64().expect("final_distance"))
        .collect();
    assert!(d.iter().all(|v| v.is_finite() && *v >= 0.0), "{d:?}");
    let mean = e["mean_final_distance"]
        .as_f64()
        .expect("mean_final_distance");
    assert!((mean - d.iter().sum::<f64>() / 3.0).abs() < 1e-12);
    assert!(e["distance"].is_string() && per.iter().all(|p| p["success"].is_boolean()));

    let out = root.path().join("export");
    closedloop()
        .args(["-q", "checkpoint", "export", "--policy-only", "--from"])
        .arg(run.join("final"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let ck = closedloop_data::Checkpoint::load(&out).expect("export");
    assert!(ck.tensors.contains_key("policy.mean.layers.0.weight"));
    assert_eq!(ck.tensors["policy.mean.layers.0.weight"].0, vec![64, 6]);
    assert!(!ck.tensors.keys().any(|k| k.starts_with("value.")));
    // A user with numpy alone rebuilds the policy from config.json's architecture block and
    // the safetensors file, and gets what `policy act` prints.
    let obs = "[0.1, -0.2, 0.3, 0.05, -0.4, 0.2]";
    let printed = closedloop()
        .args(["policy", "act", "--obs", obs, "--checkpoint"])
        .arg(&out)
        .output()
        .expect("policy act");
    assert!(
        printed.status.success(),
        "{}",
        String::from_utf8_lossy(&printed.stderr)
    );
    let script = r#"
import json, struct, sys
import numpy as np
root, obs, printed = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3])
raw = open(f"{root}/model.safetensors", "rb").read()
n = struct.unpack("<Q", raw[:8])[0]
header = json.loads(raw[8:8 + n])
def t(name):
    h = header[name]; a, b = h["data_offsets"]
    return np.frombuffer(raw[8 + n + a: 8 + n + b], dtype="<f4").reshape(h["shape"]).astype(np.float64)
cfg = json.load(open(f"{root}/config.json"))
arch = cfg["architecture"]
assert arch["input"]["size"] == len(obs) == len(arch["input"]["names"])
x = np.clip((np.array(obs) - t("obs_norm.mean")) / np.sqrt(t("obs_norm.var") + 1e-8),
            -cfg["obs_norm_clip"], cfg["obs_norm_clip"])
for layer in arch["policy"]["layers"]:
    x = t(layer["weight"]) @ x + t(layer["bias"])
    if layer["activation"] == "tanh":
        x = np.tanh(x)
    else:
        assert layer["activation"] is None, layer
assert len(x) == len(arch["policy"]["action_names"]) == len(printed)
assert np.allclose(x, printed, atol=1e-5), (x, printed)
print("ok")
"#;
    let printed = String::from_utf8_lossy(&printed.stdout).trim().to_string();
    closedloop_e2e::run_python_check(
        "numpy rebuild of the exported policy",
        script,
        &[out.to_str().expect("utf8"), obs, &printed],
    );
    // JSONL on stdin: one action per line; a wrong width is one clear line.
    closedloop()
        .args(["policy", "act", "--checkpoint"])
        .arg(&out)
        .write_stdin(format!("{obs}\n{obs}\n"))
        .assert()
        .success()
        .stdout(predicates::function::function(|s: &str| {
            s.lines().count() == 2
        }));
    closedloop()
        .args(["policy", "act", "--obs", "[1, 2]", "--checkpoint"])
        .arg(&out)
        .assert()
        .code(1)
        .stderr(contains("2 values, the policy observes 6"));

    // The run folder is not replaced without --overwrite.
    train(root.path(), &[])
        .failure()
        .stderr(contains("--overwrite"));
}

#[test]
fn bad_settings_and_damaged_checkpoints_are_clear_errors() {
    let root = tempfile::tempdir().expect("tempdir");
    train(root.path(), &["--preset", "warp"])
        .failure()
        .stderr(contains("unknown preset 'warp'"));
    train(root.path(), &["--agents", "0", "--run", "zero"])
        .failure()
        .stderr(contains("agents"));
    assert!(
        entries(root.path()).is_empty(),
        "{:?}",
        entries(root.path())
    );

    train(root.path(), &[]).success();
    let ck = root.path().join("tiny/final");
    // Drop one tensor and reshape another: loading names both.
    let mut c = closedloop_data::Checkpoint::load(&ck).expect("ck");
    c.tensors.remove("value.net.layers.1.bias");
    c.tensors
        .insert("policy.log_std".into(), (vec![3], vec![0.0; 3]));
    closedloop_data::Checkpoint::save(&ck, &c.tensors, &c.config, &c.metrics).expect("save");
    closedloop()
        .args(["-q", "eval", "--episodes", "1", "--checkpoint"])
        .arg(&ck)
        .assert()
        .failure()
        .stderr(contains("missing tensor 'value.net.layers.1.bias'"))
        .stderr(contains("'policy.log_std' has shape [3]"));
    closedloop()
        .args(["-q", "checkpoint", "export", "--model", "resnet", "--out"])
        .arg(root.path().join("x"))
        .assert()
        .failure()
        .stderr(contains("unknown model 'resnet'"));
}

#[test]
fn train_pose_on_a_recorded_image_dataset_and_its_errors() {
    let root = tempfile::tempdir().expect("tempdir");
    let ds = root.path().join("ds");
    closedloop()
        .args([
            "-q",
            "dataset",
            "record",
            "--scene",
            "reacher_v1",
            "--episodes",
            "3",
        ])
        .args(["--camera", "top", "--size", "64x64", "--out"])
        .arg(&ds)
        .assert()
        .success();
    let pose = |extra: &[&str]| {
        closedloop()
            .args(["-q", "train", "pose", "--epochs", "2", "--dataset"])
            .arg(&ds)
            .arg("--checkpoints")
            .arg(root.path())
            .args(extra)
            .assert()
    };
    pose(&[
        "--label-names",
        "site:fingertip:x,site:fingertip:y",
        "--holdout",
        "0.34",
    ])
    .success();
    let run = root.path().join("pose-ds");
    let lines = std::fs::read_to_string(run.join("metrics.jsonl")).expect("metrics");
    let last: serde_json::Value =
        serde_json::from_str(lines.lines().last().expect("line")).expect("json");
    assert!(
        last["heldout_point_error_cm"]
            .as_f64()
            .expect("cm")
            .is_finite()
    );
    let ck = closedloop_data::Checkpoint::load(&run.join("final")).expect("checkpoint");
    assert_eq!(ck.tensors["pose_head.weight"].0, vec![2, 64]);
    pose(&["--label-names", "site:elbow:x", "--run", "bad"])
        .failure()
        .stderr(contains("no dimension 'site:elbow:x'"));
    pose(&["--image", "observation.state", "--run", "bad2"])
        .failure()
        .stderr(contains("not an image or video feature"));
}

#[test]
fn train_trpo_and_evaluate_it() {
    let root = tempfile::tempdir().expect("tempdir");
    closedloop()
        .args([
            "-q",
            "train",
            "trpo",
            "--task",
            "point_mass_v1",
            "--iterations",
            "2",
        ])
        .args([
            "--agents",
            "2",
            "--steps",
            "50",
            "--eval-episodes",
            "0",
            "--checkpoints",
        ])
        .arg(root.path())
        .assert()
        .success();
    let ck = root.path().join("trpo-point_mass_v1/final");
    let c = closedloop_data::Checkpoint::load(&ck).expect("checkpoint");
    assert_eq!(c.config["algo"], "trpo");
    assert_eq!(c.config["train"]["max_kl"], 0.01);
    closedloop()
        .args(["-q", "eval", "--episodes", "2", "--checkpoint"])
        .arg(&ck)
        .assert()
        .success();
    closedloop()
        .args([
            "-q",
            "train",
            "trpo",
            "--lr",
            "0.1",
            "--run",
            "x",
            "--checkpoints",
        ])
        .arg(root.path())
        .assert()
        .failure()
        .stderr(contains("PPO settings"));
}

/// MDGPS with the Burn MLP global policy: trains, evaluates from `final/`, resumes from
/// `state.json`, and rejects an unknown policy family.
#[test]
fn mdgps_with_an_mlp_global_policy() {
    let root = tempfile::tempdir().expect("tempdir");
    let train = |extra: &[&str]| {
        closedloop()
            .args([
                "-q",
                "train",
                "traj",
                "--algo",
                "lqr",
                "--task",
                "reacher_v1",
            ])
            .args([
                "--conditions",
                "2",
                "--samples",
                "5",
                "--mdgps",
                "--checkpoints",
            ])
            .arg(root.path())
            .args(extra)
            .assert()
    };
    train(&[
        "--iterations",
        "2",
        "--policy",
        "mlp",
        "--policy-hidden",
        "16,16",
    ])
    .success();
    let ck = root.path().join("lqr-reacher_v1/final");
    let c = closedloop_data::Checkpoint::load(&ck).expect("checkpoint");
    assert_eq!(c.config["policy"], "mlp");
    assert_eq!(c.tensors["policy.net.layers.0.weight"].0, vec![16, 12]);
    closedloop()
        .args(["-q", "eval", "--episodes", "3", "--checkpoint"])
        .arg(&ck)
        .assert()
        .success();
    train(&["--iterations", "3", "--policy", "mlp", "--resume"]).success();
    train(&["--iterations", "1", "--policy", "rbf", "--run", "bad"])
        .failure()
        .stderr(contains("unknown --policy 'rbf'"));
}

/// A run killed (SIGKILL) mid-training and resumed ends exactly as the unkilled run of the
/// same seed: the same metrics line for every iteration (none twice) and the same weights.
#[test]
fn a_killed_ppo_run_resumes_to_the_same_result() {
    let root = tempfile::tempdir().expect("tempdir");
    let args = |run: &str, iterations: &str| -> Vec<String> {
        [
            "-q",
            "--seed",
            "4",
            "train",
            "ppo",
            "--task",
            "point_mass_v1",
            "--iterations",
            iterations,
            "--agents",
            "2",
            "--steps",
            "200",
            "--epochs",
            "2",
            "--eval-episodes",
            "2",
            "--save-every",
            "1",
            "--run",
            run,
            "--checkpoints",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([root.path().display().to_string()])
        .collect()
    };
    closedloop().args(args("straight", "8")).assert().success();
    // The same run, killed once its third iteration is logged (mid-way through a later one,
    // or between the log line and the save: either way the resume redoes what was lost).
    let log = root.path().join("killed/metrics.jsonl");
    closedloop_e2e::kill_after_lines(args("killed", "8"), &log, 3, 120, 20);
    assert!(
        !root.path().join("killed/final").exists(),
        "killed before the end"
    );
    let mut resume = args("killed", "8");
    resume.push("--resume".into());
    closedloop().args(&resume).assert().success();
    let read = |run: &str| std::fs::read_to_string(root.path().join(run).join("metrics.jsonl"));
    assert_eq!(read("straight").expect("log"), read("killed").expect("log"));
    let w = |run: &str| std::fs::read(root.path().join(run).join("final/model.safetensors"));
    assert!(w("straight").expect("weights") == w("killed").expect("weights"));
    // Bad resumes: another algorithm, other settings, a run that does not exist.
    let mut trpo = resume.clone();
    trpo[4] = "trpo".into();
    let out = closedloop().args(&trpo).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a ppo run"));
    let mut agents = resume.clone();
    let at = agents
        .iter()
        .position(|a| a == "--agents")
        .expect("--agents")
        + 1;
    agents[at] = "3".into();
    closedloop()
        .args(&agents)
        .assert()
        .code(1)
        .stderr(contains("agents: the run has 2, this command 3"));
    let mut missing = args("nothing-here", "8");
    missing.push("--resume".into());
    closedloop()
        .args(&missing)
        .assert()
        .code(1)
        .stderr(contains("no run folder"));
}
