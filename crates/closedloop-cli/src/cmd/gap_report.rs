//! The human side of `gap diagnose`: `report.md` (verdict, localisation, ranking, horizon,
//! what was discarded), its PNG plots (per-dimension residual over time before/after for
//! the two largest dimensions against the noise floor; the candidate ranking), and `corrected.json`.

use closedloop_repro::bars::BarChart;
use closedloop_repro::plot::{LinePlot, Series};
use closedloop_repro::report::Report;
use closedloop_sim2real::gap::score::finite_mean;
use closedloop_sim2real::gap::{Corrected, Diagnosis};
use std::fmt::Write;

/// `corrected.json`: the verdict's effects, their model part as overrides and the rest
/// (command and sensor effects) named as runtime effects.
pub fn corrected(scene_arg: &str, d: &Diagnosis) -> Corrected {
    Corrected {
        scene: scene_arg.to_string(),
        effects: d.verdict.effects.clone(),
        overrides: d.overrides.clone(),
        runtime: d
            .verdict
            .effects
            .iter()
            .filter(|e| e.effect.is_runtime())
            .cloned()
            .collect(),
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("diverged".into(), |v| format!("{v:.3}"))
}

/// The report folder's content.
pub fn report(d: &Diagnosis, scene_arg: &str) -> anyhow::Result<Report> {
    let mut md = String::new();
    let v = &d.verdict;
    writeln!(
        md,
        "# Sim-to-real gap: {} against {}\n",
        scene_arg, d.dataset
    )?;
    writeln!(md, "**{}**\n", v.summary)?;
    if !v.alternatives.is_empty() {
        let alt: Vec<String> = v.alternatives.iter().map(|e| format!("{e:.4}")).collect();
        writeln!(
            md,
            "Fits the held-out episodes about as well (the data cannot tell them apart): {}.\n",
            alt.join(", ")
        )?;
    }
    writeln!(
        md,
        "| held-out discrepancy | nominal | corrected | corrected model's bootstrap mean | shrink | shrink above noise |\n|---|---|---|---|---|---|\n| mean (residual/σ)² | {:.3} | {:.3} | {:.3} | {:.1}% | {:.1}% |\n",
        d.discrepancy.baseline_heldout,
        d.discrepancy.corrected_heldout,
        d.discrepancy.noise_floor,
        100.0 * v.heldout_shrink,
        100.0 * v.excess_shrink
    )?;
    writeln!(
        md,
        "## The test\n\n{}; α = {}.\n",
        v.test.method, v.test.alpha
    )?;
    writeln!(
        md,
        "| model | held-out discrepancy | bootstrap mean | sd | z | p | p (empirical) | draws | re-fit |\n|---|---|---|---|---|---|---|---|---|"
    )?;
    for t in [&v.test.nominal, &v.test.corrected].into_iter().flatten() {
        writeln!(
            md,
            "| {} | {:.3} | {:.3} | {:.3} | {:.2} | {:.4} | {:.3} | {} | {} |",
            t.model,
            t.statistic,
            t.null_mean,
            t.null_sd,
            t.z,
            t.p_value,
            t.p_empirical,
            t.draws,
            t.refit
        )?;
    }
    if let Some(z) = v.test.improvement_z {
        writeln!(
            md,
            "The corrected model fits the held-out segments better than the nominal one by a paired z of {z:.2} (at {} or more, with a total improvement above √2 of that many nominal bootstrap spreads, there is a gap whatever the nominal test says).\n",
            closedloop_sim2real::gap::DiagnoseConfig::default().tie_z
        )?;
    }
    let noise: Vec<String> = d
        .noise
        .iter()
        .zip(&d.noise_model.measurement)
        .zip(&d.noise_model.grid)
        .map(|(((n, _), m), g)| match g {
            Some(g) => format!("{n} {m:.2e} (on a {:.2e} grid)", g.step),
            None => format!("{n} {m:.2e}"),
        })
        .collect();
    let process: Vec<String> = d
        .noise_model
        .process
        .iter()
        .map(|p| format!("{p:.2e}"))
        .collect();
    writeln!(
        md,
        "\nFitted noise: measurement {}; process (generalised force per dof, per frame) [{}].\n\nHistory before the recording: {}.\n",
        noise.join(", "),
        process.join(", "),
        d.history.method
    )?;
    if !d.estimated_velocities.is_empty() {
        writeln!(
            md,
            "Observed by position only (anchor velocities estimated from past positions): {}.\n",
            d.estimated_velocities.join(", ")
        )?;
    }
    if let Some(s) = &v.separate_by {
        writeln!(md, "To tell the alternatives apart: {s}.\n")?;
    }
    writeln!(md, "## Where\n")?;
    match d.location.onset_s {
        Some(t) => writeln!(
            md,
            "The gap stands above twice the noise floor from **{t:.2} s** on.\n"
        )?,
        None => writeln!(
            md,
            "The episode-averaged residual never exceeds twice the noise floor.\n"
        )?,
    }
    writeln!(md, "| dimension | share |\n|---|---|")?;
    for s in d.location.dims.iter().take(8) {
        writeln!(md, "| {} | {:.1}% |", s.name, 100.0 * s.share)?;
    }
    if !d.location.joints.is_empty() {
        writeln!(
            md,
            "\nWhere the missing generalised force acts (the nominal model's one-frame velocity errors through M(q), over what noise alone gives):\n\n| joint | share | excess over noise |\n|---|---|---|"
        )?;
        for j in &d.location.joints {
            writeln!(
                md,
                "| {} | {:.1}% | {:.2} |",
                j.name,
                100.0 * j.share,
                j.excess
            )?;
        }
    }
    writeln!(
        md,
        "\n| phase | frames | residual share | lift |\n|---|---|---|---|"
    )?;
    for p in &d.location.phases {
        writeln!(
            md,
            "| {} | {:.1}% | {:.1}% | {:.2} |",
            p.phase,
            100.0 * p.frames,
            100.0 * p.share,
            p.lift
        )?;
    }
    writeln!(md, "\n![residual over time](residual_over_time.png)\n")?;
    writeln!(md, "## Candidates (ranked on held-out episodes)\n")?;
    writeln!(
        md,
        "| # | effect | target | value | nominal | train | held-out | shrink | refined |\n|---|---|---|---|---|---|---|---|---|"
    )?;
    for (i, c) in d.candidates.iter().enumerate().take(15) {
        writeln!(
            md,
            "| {} | {} | {} | {:.4} | {:.4} | {} | {} | {} | {} |",
            i + 1,
            c.effect.name(),
            c.target,
            c.value,
            c.nominal,
            fmt_opt(c.train),
            fmt_opt(c.heldout),
            c.heldout_shrink
                .map_or("—".into(), |s| format!("{:.1}%", 100.0 * s)),
            if c.refined { "CEM" } else { "grid" }
        )?;
    }
    writeln!(md, "\n![ranking](ranking.png)\n")?;
    writeln!(md, "## Forward selection\n")?;
    for s in &d.selection {
        let names: Vec<String> = s.effects.iter().map(|e| format!("{e:.4}")).collect();
        writeln!(
            md,
            "- {} → held-out {} ({})",
            names.join(" + "),
            fmt_opt(s.heldout),
            if s.accepted { "kept" } else { "rejected" }
        )?;
    }
    writeln!(md, "\n## Method\n")?;
    writeln!(
        md,
        "- Commands: {}. Train episodes {:?}, held out {:?}.",
        d.commands, d.train_episodes, d.heldout_episodes
    )?;
    writeln!(
        md,
        "- Multiple shooting every {} frames ({:.2} s): {}.",
        d.horizon.frames, d.horizon.seconds, d.horizon.why
    )?;
    for t in &d.horizon.tried {
        writeln!(
            md,
            "  - {} frames: nominal {:.3}, floor {:.3}",
            t.frames, t.baseline, t.floor
        )?;
    }
    writeln!(
        md,
        "- Noise levels (from 2nd–6th differences, refined with the corrected model's one-frame errors): {}.",
        d.noise
            .iter()
            .map(|(n, s)| format!("{n} {s:.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    writeln!(
        md,
        "- {} hypotheses scored, {} discarded (the scene diverged); {:.1} s.",
        d.evaluated, d.diverged, d.elapsed_s
    )?;
    for w in &d.warnings {
        writeln!(md, "- warning: {w}")?;
    }
    let top: Vec<usize> = d
        .location
        .dims
        .iter()
        .take(2)
        .filter_map(|s| d.profiles.names.iter().position(|n| *n == s.name))
        .collect();
    let smooth = |v: &[Vec<f64>], k: usize| -> Vec<f64> {
        // Mean over each shooting segment, so that anchor frames (NaN) do not break lines.
        let h = d.horizon.frames.max(1);
        (0..v.len())
            .map(|f| {
                let s = f - f % h;
                finite_mean((s..(s + h).min(v.len())).map(|i| v[i][k]))
            })
            .collect()
    };
    let n = d
        .profiles
        .time_s
        .len()
        .min(d.profiles.before.len())
        .min(d.profiles.after.len());
    let mut series = Vec::new();
    for &k in &top {
        for (label, table) in [
            ("nominal", &d.profiles.before),
            ("corrected", &d.profiles.after),
        ] {
            let y: Vec<f64> = smooth(&table[..n], k)
                .into_iter()
                .map(|v| v.max(1e-3).log10())
                .collect();
            let (x, mean): (Vec<f64>, Vec<f64>) = d.profiles.time_s[..n]
                .iter()
                .copied()
                .zip(y)
                .filter(|(_, y)| y.is_finite())
                .unzip();
            series.push(Series {
                name: format!("{} ({label})", d.profiles.names[k]),
                x,
                mean,
                std: None,
            });
        }
    }
    if d.discrepancy.noise_floor.is_finite() && n > 0 {
        series.push(Series {
            name: "noise floor (all dimensions)".into(),
            x: vec![d.profiles.time_s[0], d.profiles.time_s[n - 1]],
            mean: vec![d.discrepancy.noise_floor.max(1e-3).log10(); 2],
            std: None,
        });
    }
    let mut plots = Vec::new();
    if series.iter().any(|s| !s.x.is_empty()) {
        plots.push((
            "residual_over_time.png".to_string(),
            LinePlot {
                title: "held-out residual per shooting segment, the two largest dimensions".into(),
                x_label: "time (s)".into(),
                y_label: "log10 mean (residual / σ)²".into(),
                series,
                log_x: false,
            }
            .into(),
        ));
    }
    let shown: Vec<_> = d.candidates.iter().take(12).collect();
    plots.push((
        "ranking.png".to_string(),
        BarChart {
            title: "held-out shrink per candidate (1 − after/before)".into(),
            x_label: "held-out shrink".into(),
            labels: shown
                .iter()
                .map(|c| format!("{}:{}", c.effect.name(), c.target))
                .collect(),
            values: shown
                .iter()
                .map(|c| c.heldout_shrink.unwrap_or(f64::NAN))
                .collect(),
            reference: Some(1.0 - d.discrepancy.noise_floor / d.discrepancy.baseline_heldout),
        }
        .into(),
    ));
    Ok(Report {
        markdown: md,
        json: serde_json::to_value(d)?,
        plots,
    })
}
