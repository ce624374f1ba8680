//! `closedloop experiment` at the tiny budget: every reproduction runs end to end and writes
//! its report (Markdown referencing its PNG plots, and JSON with one entry per method).

use closedloop_e2e::closedloop;
use predicates::str::contains;

fn check(name: &str, methods: &[&str]) {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join(name);
    closedloop()
        .args(["--quiet", "experiment", name, "--budget", "tiny", "--out"])
        .arg(&out)
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("valid json");
    assert_eq!(json["budget"], "tiny");
    let results = json["results"].as_array().expect("results");
    for m in methods {
        assert!(md.contains(m), "{m} missing from the report");
        assert!(
            results.iter().any(|r| r["method"] == *m),
            "{m} missing from results.json"
        );
    }
    let pngs: Vec<_> = std::fs::read_dir(&out)
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
        .collect();
    assert!(!pngs.is_empty());
    for p in pngs {
        let bytes = std::fs::read(p.path()).expect("png");
        assert_eq!(&bytes[..4], b"\x89PNG");
        let name = p.file_name().to_string_lossy().to_string();
        assert!(md.contains(&name), "report does not show {name}");
    }
}

#[test]
fn gripper_pusher_comparison_runs_at_the_tiny_budget() {
    check("fig3.3-gripper", &["PI2", "LQR-FLM", "PILQR"]);
}

#[test]
fn point_mass_comparison_runs_at_the_tiny_budget() {
    check("fig2.6-point-mass", &["PI-GPS", "PI-GPS-W", "REPS"]);
}

#[test]
fn door_comparison_runs_at_the_tiny_budget() {
    check(
        "fig3.4-door",
        &["MDGPS-PILQR", "MDGPS-LQR-FLM", "MDGPS-PI2"],
    );
}

#[test]
fn reacher_comparison_runs_at_the_tiny_budget() {
    check(
        "fig3.3-reacher",
        &["MDGPS-LQR-FLM", "MDGPS-PILQR", "MDGPS-PI2", "PPO", "TRPO"],
    );
}

#[test]
fn drawer_domain_randomisation_runs_at_the_tiny_budget() {
    check("fig7.4-drawer-dr", &["σ = 2 cm", "σ = 10 cm"]);
}

#[test]
fn drawer_simopt_runs_at_the_tiny_budget() {
    check("fig7.4-drawer-simopt", &["real cabinet at 15 cm"]);
}

#[test]
fn swing_peg_simopt_runs_at_the_tiny_budget() {
    check("fig7.7-swing-peg", &["SimOpt", "control"]);
}

#[test]
fn unknown_experiments_and_budgets_are_clear_errors() {
    closedloop()
        .args(["experiment", "fig9.9", "--out", "/tmp/never"])
        .assert()
        .failure()
        .stderr(contains("known: fig3.3-gripper"));
    closedloop()
        .args(["experiment", "fig3.3-gripper", "--budget", "huge"])
        .assert()
        .failure()
        .stderr(contains("tiny, small or full"));
    closedloop()
        .args(["experiment", "list"])
        .assert()
        .success()
        .stdout(contains("fig2.6-point-mass"));
}
