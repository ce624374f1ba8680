//! Robustness of the trajectory optimisers on a contact-rich task (gripper pusher, hard
//! condition): many PILQR iterations — LQR-FLM's dual search and PD regularisation, PI2's
//! temperatures and covariances, the GMM prior — must never panic, never produce NaN or
//! infinity, and never collapse a covariance (the failure the reference implementation's
//! users reported after ~15 iterations). The 1000-iteration version is `--ignored` (≈5 min
//! in release); CI runs 100.

use closedloop_e2e::closedloop;
use std::path::Path;

fn all_finite(v: &serde_json::Value, path: &str) {
    match v {
        serde_json::Value::Null => panic!("null (a NaN or infinity) at {path}"),
        serde_json::Value::Number(n) => {
            assert!(n.as_f64().is_some_and(f64::is_finite), "{n} at {path}")
        }
        // nalgebra matrices serialise as [data, nrows, ncols], a static dimension (the one
        // column of a vector) as null: only the data must be finite.
        serde_json::Value::Array(a) if a.len() == 3 && a[0].is_array() && a[2].is_null() => {
            all_finite(&a[0], &format!("{path}.data"))
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                all_finite(x, &format!("{path}[{i}]"));
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                if k != "previous" {
                    all_finite(x, &format!("{path}.{k}"));
                }
            }
        }
        _ => {}
    }
}

fn run(iterations: usize) {
    let tmp = tempfile::tempdir().expect("tmp");
    closedloop()
        .args([
            "--quiet",
            "train",
            "traj",
            "--algo",
            "pilqr",
            "--task",
            "gripper_pusher_v1",
        ])
        .args([
            "--conditions",
            "thesis:0",
            "--samples",
            "5",
            "--horizon",
            "20",
        ])
        .args([
            "--iterations",
            &iterations.to_string(),
            "--run",
            "robust",
            "--checkpoints",
        ])
        .arg(tmp.path())
        .assert()
        .success();
    let dir = tmp.path().join("robust");
    let lines = std::fs::read_to_string(dir.join("history.jsonl")).expect("history");
    let h: Vec<serde_json::Value> = lines
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert_eq!(h.len(), iterations);
    for s in &h {
        all_finite(&s["cost"], "cost");
        all_finite(&s["local"], "local");
    }
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).expect("state"))
            .expect("json");
    let locals = &state["trainer"]["locals"];
    all_finite(locals, "locals");
    // Covariances stay above the floor (1e-6 by default): exploration never dies.
    let covs = locals[0]["controller"]["covs"].as_array().expect("covs");
    for c in covs {
        let data = c.as_array().expect("matrix")[0].as_array().expect("data");
        let diag = data[0].as_f64().expect("entry");
        assert!(diag >= 1e-6 * (1.0 - 1e-9), "variance {diag}");
    }
    assert!(Path::new(&dir.join("final/model.safetensors")).exists());
}

#[test]
fn a_hundred_pilqr_iterations_on_a_contact_task_stay_finite() {
    run(100);
}

#[test]
#[ignore = "about 5 minutes in release; run with --ignored"]
fn a_thousand_pilqr_iterations_on_a_contact_task_stay_finite() {
    run(1000);
}
