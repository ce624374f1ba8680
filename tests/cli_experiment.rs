//! `closedloop experiment` at the tiny budget: every reproduction runs end to end and writes
//! its report (Markdown referencing its PNG plots, and JSON with one entry per method).

use closedloop_e2e::closedloop;
use predicates::prelude::*;
use predicates::str::contains;

/// Runs `name` at the tiny budget and checks its report; returns the report folder (and
/// the temporary directory that holds it).
fn check(name: &str, methods: &[&str]) -> (tempfile::TempDir, std::path::PathBuf) {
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
    (tmp, out)
}

#[test]
fn gripper_pusher_comparison_runs_at_the_tiny_budget() {
    check("fig3.3-gripper", &["PI2", "LQR-FLM", "PILQR"]);
}

#[test]
fn point_mass_comparison_runs_at_the_tiny_budget() {
    let (_tmp, out) = check("fig2.6-point-mass", &["PI-GPS", "PI-GPS-W", "REPS"]);
    // The report is ours (marked), so a second run replaces it only with --overwrite.
    let before = std::fs::read(out.join("results.json")).expect("json");
    let again = |extra: &[&str]| {
        let mut c = closedloop();
        c.args([
            "--quiet",
            "experiment",
            "fig2.6-point-mass",
            "--budget",
            "tiny",
        ])
        .args(extra)
        .arg("--out")
        .arg(&out);
        c.assert()
    };
    again(&[])
        .failure()
        .stderr(contains("already holds a report (pass --overwrite"));
    assert_eq!(
        std::fs::read(out.join("results.json")).expect("kept"),
        before
    );
    again(&["--overwrite", "--seed", "5"]).success();
    assert!(out.join("report.md").is_file() && out.join(".closedloop").is_file());
    let siblings: Vec<String> = std::fs::read_dir(out.parent().expect("parent"))
        .expect("ls")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        siblings,
        ["fig2.6-point-mass"],
        "no temporary left beside it"
    );
    // A folder closedloop did not write is never replaced.
    let mine = out.parent().expect("parent").join("notes");
    std::fs::create_dir_all(&mine).expect("mkdir");
    std::fs::write(mine.join("draft.md"), b"mine").expect("write");
    closedloop()
        .args([
            "--quiet",
            "experiment",
            "fig2.6-point-mass",
            "--overwrite",
            "--out",
        ])
        .arg(&mine)
        .assert()
        .failure()
        .stderr(contains("not a folder closedloop wrote"));
    assert_eq!(std::fs::read(mine.join("draft.md")).expect("kept"), b"mine");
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
        .stderr(contains("known: ").and(contains("fig3.3-gripper")));
    closedloop()
        .args(["experiment", "fig3.3-gripper", "--budget", "huge"])
        .assert()
        .failure()
        .stderr(contains("tiny, small or full"));
    closedloop()
        .args(["experiment", "fig3.3-gripper", "--checkpoints", "/tmp"])
        .assert()
        .failure()
        .stderr(contains("read only by fig5.6-pouring"));
    closedloop()
        .args(["experiment", "fig3.3-gripper", "--reward-norm", "frame"])
        .assert()
        .failure()
        .stderr(contains("--reward-norm is read only by fig5.6-pouring"));
    closedloop()
        .args(["experiment", "fig5.6-pouring", "--reward-norm", "instance"])
        .assert()
        .failure()
        .stderr(contains("expected running, domain or frame"));
    let empty = tempfile::tempdir().expect("tmp");
    closedloop()
        .args(["experiment", "fig5.6-pouring", "--checkpoints"])
        .arg(empty.path())
        .args(["--out", "/tmp/never"])
        .assert()
        .failure()
        .stderr(contains("no <method>/best_loss TCN checkpoint"));
    closedloop()
        .args(["experiment", "list"])
        .assert()
        .success()
        .stdout(contains("fig2.6-point-mass"));
}

/// Runs a chapter-2 visuomotor experiment at the tiny budget; returns its report folder's
/// Markdown and JSON (checked for PNGs shown by the report).
fn run_tiny(name: &str, out: &std::path::Path) -> (String, serde_json::Value) {
    closedloop()
        .args(["--quiet", "experiment", name, "--budget", "tiny", "--out"])
        .arg(out)
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    let json =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("valid json");
    for e in std::fs::read_dir(out).expect("dir").filter_map(|e| e.ok()) {
        let name = e.file_name().to_string_lossy().to_string();
        if name.ends_with(".png") {
            assert_eq!(&std::fs::read(e.path()).expect("png")[..4], b"\x89PNG");
            assert!(md.contains(&name), "report does not show {name}");
        }
    }
    (md, json)
}

#[test]
fn visuomotor_adaptation_runs_at_the_tiny_budget() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (md, json) = run_tiny("fig2.4-adaptation", &tmp.path().join("a"));
    let cases = json["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 3);
    for c in [
        "door opening, PI2",
        "door opening, LQR-FLM",
        "pick-and-place, PI2",
    ] {
        assert!(md.contains(c), "{c}");
        assert!(cases.iter().any(|r| r["case"] == c));
    }
    assert!(
        cases
            .iter()
            .all(|c| c["mean"].as_array().is_some_and(|m| m.len() == 2))
    );
}

#[test]
fn visuomotor_generalisation_runs_at_the_tiny_budget() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (md, json) = run_tiny("fig2.7-door", &tmp.path().join("d"));
    let arms = json["arms"].as_array().expect("arms");
    assert_eq!(arms.len(), 2);
    assert!(md.contains("global sampling") && md.contains("local sampling only"));
    assert!(md.contains("320×256"), "the thesis-size timing is reported");
    for a in arms {
        assert_eq!(a["history"].as_array().map(Vec::len), Some(2));
        assert!(a["final_success_percent"].is_number());
    }
    assert!(
        json["frame_cost"][1]["trunk_ms"]
            .as_f64()
            .is_some_and(|v| v > 0.0)
    );
}

#[test]
fn tcn_tables_run_at_the_tiny_budget_and_export_their_checkpoints() {
    let (_tmp, out) = check(
        "tcn-tables",
        &[
            "mv-triplet",
            "mv-npairs",
            "mv-lifted",
            "sv-triplet",
            "shuffle-learn",
            "random",
            "untrained TCN",
        ],
    );
    for sel in ["best_loss", "best_classification"] {
        assert!(
            out.join(format!("checkpoints/mv-npairs/{sel}/model.safetensors"))
                .exists()
        );
    }
    // fig5.6-pouring takes those checkpoints instead of training its own.
    let pour = out.join("pour");
    closedloop()
        .args([
            "--quiet",
            "experiment",
            "fig5.6-pouring",
            "--budget",
            "tiny",
        ])
        .arg("--checkpoints")
        .arg(out.join("checkpoints"))
        .args(["--reward-norm", "domain", "--out"])
        .arg(&pour)
        .assert()
        .success();
    let md = std::fs::read_to_string(pour.join("report.md")).expect("report.md");
    assert!(md.contains("TCNs loaded from"), "{md}");
    assert!(md.contains("--reward-norm domain") && md.contains("batch norm: `domain`"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(pour.join("results.json")).expect("json"))
            .expect("valid json");
    let rows = json["results"].as_array().expect("results");
    for m in ["mv-npairs", "mv-lifted", "sv-triplet", "untrained TCN"] {
        assert!(rows.iter().any(|r| r["method"] == m), "{m}");
    }
    assert_eq!(json["tcn_training"].as_array().map(Vec::len), Some(5));
}

#[test]
fn tcn_reward_imitation_runs_at_the_tiny_budget() {
    let (_tmp, out) = check(
        "fig5.6-pouring",
        &[
            "mv-triplet",
            "sv-triplet",
            "shuffle-learn",
            "untrained TCN",
            "raw pixels (4×4)",
        ],
    );
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(md.contains("pour-rank accuracy"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("valid json");
    let checks = json["reward_checks"].as_array().expect("reward checks");
    assert_eq!(checks.len(), 5);
    assert!(checks.iter().all(|c| {
        c["check"]["pour_rank_accuracy"]
            .as_f64()
            .is_some_and(|a| (0.0..=1.0).contains(&a))
    }));
}

#[test]
fn pose_imitation_runs_at_the_tiny_budget() {
    check(
        "table5.4-pose",
        &[
            "Self",
            "Human",
            "TC+Self",
            "TC+Human",
            "TC+Human+Self",
            "random poses",
            "mean robot pose",
        ],
    );
}

#[test]
fn intention_gan_reacher_runs_at_the_tiny_budget() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (md, json) = run_tiny("fig6.3-reacher", &tmp.path().join("f"));
    let variants = json["results"][0]["variants"].as_array().expect("variants");
    assert_eq!(variants.len(), 4);
    for v in variants {
        let name = v["variant"]["name"].as_str().expect("name");
        assert!(md.contains(name), "{name} missing from the report");
        let c = &v["coverage"];
        assert!(c["covered"].as_u64().expect("covered") <= 2);
        let mi = c["normalised_mi"].as_f64().expect("mi");
        assert!((0.0..=1.0 + 1e-9).contains(&mi), "{mi}");
        assert_eq!(
            v["log"].as_array().map(Vec::len),
            Some(2),
            "one log line per iteration"
        );
    }
    assert!(md.contains("env-steps/s"), "performance table");
}

#[test]
fn one_target_two_intentions_runs_at_the_tiny_budget() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("f");
    let (md, json) = run_tiny("fig6.4-one-target", &out);
    let results = json["results"].as_array().expect("results");
    assert_eq!(results.len(), 2, "with and without the intention cost");
    for r in results {
        let sep = r["separation"].as_f64().expect("separation");
        assert!(sep.is_finite() && sep >= 0.0, "{sep}");
        assert_eq!(r["reached"].as_array().map(Vec::len), Some(2));
        let visits = r["visits"].as_array().expect("visits");
        assert_eq!(visits.len(), 2, "one heat map per intention");
        assert!(
            visits
                .iter()
                .all(|v| !v.as_array().expect("points").is_empty())
        );
    }
    assert!(md.contains("paths apart"));
    assert!(out.join("fig6_4_heatmaps_with_intention_cost.png").exists());
}

#[test]
fn walker_three_skills_runs_at_the_tiny_budget() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("f");
    let (md, json) = run_tiny("fig6.5-walker", &out);
    let r = &json["results"];
    assert_eq!(r["experts"].as_array().map(Vec::len), Some(3));
    let variants = r["variants"].as_array().expect("variants");
    assert_eq!(variants.len(), 2, "with and without the intention cost");
    for v in variants {
        let rows = v["normalised"].as_array().expect("normalised");
        assert_eq!(rows.len(), 3, "one row per intention");
        assert!(
            rows.iter()
                .all(|row| row.as_array().map(Vec::len) == Some(3))
        );
    }
    assert!(md.contains("run backward") && md.contains("Skills covered"));
    // At this budget no expert beats a zero action, so only the diagnostics are drawn.
    assert!(out.join("diagnostics_walker.png").exists());
}

#[test]
fn gripper_grasp_switch_push_runs_at_the_tiny_budget() {
    let tmp = tempfile::tempdir().expect("tmp");
    let out = tmp.path().join("f");
    let (md, json) = run_tiny("fig6.6-gripper", &out);
    let r = &json["results"];
    assert_eq!(r["experts"].as_array().map(Vec::len), Some(2));
    for key in ["switched", "success", "final_distance"] {
        assert!(r["experts_switched"][key].is_number(), "{key}");
    }
    let variants = r["variants"].as_array().expect("variants");
    assert_eq!(variants.len(), 2, "with and without the intention cost");
    for v in variants {
        let rows = v["sub_tasks"].as_array().expect("sub-task table");
        assert_eq!(rows.len(), 2, "one row per intention");
        assert_ne!(v["grasp_intention"], v["push_intention"]);
        assert!(v["kept"]["success"].is_number());
    }
    assert!(md.contains("grasp expert → push expert") && md.contains("Grasping option"));
    for png in [
        "fig6_6_gripper_categorical_with_intention_cost_timelapse.png",
        "fig6_6_gripper_categorical_without_intention_cost_paths.png",
        "diagnostics_gripper.png",
    ] {
        assert!(out.join(png).exists(), "{png}");
    }
}
