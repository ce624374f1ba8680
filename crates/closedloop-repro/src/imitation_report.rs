//! The write-up of Figs. 6.3–6.4 (`imitation_reacher`): the experts' quality, a table of
//! the computed measures per target count and generator variant, the first test reset's
//! fingertip paths per intention (Fig. 6.3), the best normalised return per intention over
//! training (Fig. 6.4) and the collapse diagnostics of Sec. 6.5 (discriminator accuracy,
//! intention-predictor loss) over iterations.

use crate::imitation_reacher::TargetsResult;
use crate::imitation_runs::{Protocol, VariantResult};
use crate::plot::{LinePlot, Series};
use crate::report::{Figure, Report};
use crate::scatter::Scatter;
use crate::{Budget, ReproError};
use serde_json::json;
use std::fmt::Write;

pub(crate) fn slug(v: &VariantResult) -> String {
    v.variant
        .name
        .replace(", ", "_")
        .replace(' ', "_")
        .to_lowercase()
}

pub(crate) fn intention_label(i: &[f64]) -> String {
    match i.iter().position(|v| *v == 1.0).filter(|_| i.len() > 1) {
        Some(c) => format!("i = {c}"),
        None => format!("i = {:+.1}", i[0]),
    }
}

fn paths_plot(k: usize, v: &VariantResult) -> Scatter {
    let mut groups = vec![("targets".to_string(), v.targets.clone())];
    for (i, path) in v.intentions.iter().zip(&v.paths) {
        groups.push((
            intention_label(i),
            path.iter().map(|p| [p[0], p[1]]).collect(),
        ));
    }
    Scatter {
        title: format!(
            "{k} targets, {}: fingertip paths (test reset 0)",
            v.variant.name
        ),
        groups,
        axes: ["fingertip x (m)".into(), "fingertip y (m)".into()],
    }
}

/// Each intention's best expert-normalised return over training (`task`: the title's
/// prefix).
pub(crate) fn curve_plot(task: &str, v: &VariantResult) -> LinePlot {
    let x: Vec<f64> = v.curve.iter().map(|c| c.iteration as f64).collect();
    LinePlot {
        title: format!("{task}, {}: per-intention return", v.variant.name),
        x_label: "generator iteration".into(),
        y_label: "best expert-normalised return".into(),
        series: v
            .intentions
            .iter()
            .enumerate()
            .map(|(n, i)| Series {
                name: intention_label(i),
                x: x.clone(),
                mean: v.curve.iter().map(|c| c.best_normalised[n]).collect(),
                std: None,
            })
            .collect(),
        log_x: false,
    }
}

/// Sec. 6.5's collapse diagnostics of every variant over iterations.
pub(crate) fn diagnostics_plot(task: &str, variants: &[VariantResult]) -> LinePlot {
    let mut series = Vec::new();
    for v in variants {
        let x: Vec<f64> = v.log.iter().map(|l| l.iteration as f64).collect();
        series.push(Series {
            name: format!("{}: D accuracy", v.variant.name),
            x: x.clone(),
            mean: v
                .log
                .iter()
                .map(|l| {
                    0.5 * (l.discriminator.expert_accuracy + l.discriminator.generator_accuracy)
                })
                .collect(),
            std: None,
        });
        if v.variant.lambda_intention > 0.0 {
            series.push(Series {
                name: format!("{}: predictor NLL", v.variant.name),
                x,
                mean: v
                    .log
                    .iter()
                    .map(|l| l.predictor_loss.unwrap_or(f64::NAN))
                    .collect(),
                std: None,
            });
        }
    }
    LinePlot {
        title: format!("{task}: Sec. 6.5 diagnostics"),
        x_label: "generator iteration".into(),
        y_label: "accuracy / nats".into(),
        series,
        log_x: false,
    }
}

/// The generator's env-steps/s and the judges' updates/s of every variant, as a table.
pub(crate) fn performance_table(md: &mut String, variants: &[VariantResult]) -> std::fmt::Result {
    writeln!(
        md,
        "\n| generator | env steps | generator env-steps/s (collection with the learned reward, and the policy step) | judge updates/s (discriminator + predictor + reward snapshot) |\n|---|---|---|---|"
    )?;
    for v in variants {
        let gen_s: f64 = v.log.iter().map(|l| l.generator_seconds).sum();
        let judge_s: f64 = v.log.iter().map(|l| l.judges_seconds).sum();
        writeln!(
            md,
            "| {} | {} | {:.0} | {:.1} |",
            v.variant.name,
            v.env_steps,
            v.env_steps as f64 / gen_s.max(1e-9),
            v.log.len() as f64 / judge_s.max(1e-9)
        )?;
    }
    Ok(())
}

/// The report of `all`.
pub(crate) fn report(
    budget: Budget,
    seed: u64,
    p: &Protocol,
    all: &[TargetsResult],
    (seconds, threads): (f64, usize),
) -> Result<Report, ReproError> {
    let mut md = String::new();
    let w = |e: std::fmt::Error| ReproError::Usage(e.to_string());
    writeln!(
        md,
        "# Figs. 6.3–6.4: multi-modal imitation on the reacher\n"
    )
    .map_err(w)?;
    writeln!(
        md,
        "Budget `{budget:?}`, seed {seed}: {} agents × {} steps per iteration, experts {} PPO \
         iterations, {} demonstration episodes per target, {} generator iterations (PPO), \
         {} test resets per intention. Wall time {:.0} s, {threads} generators trained at a \
         time.\n",
        p.agents,
        p.steps,
        p.expert_iterations,
        p.demo_episodes,
        p.gan_iterations,
        p.test_episodes,
        seconds
    )
    .map_err(w)?;
    let mut plots: Vec<(String, Figure)> = Vec::new();
    for t in all {
        let k = t.targets;
        writeln!(md, "## {k} targets\n").map_err(w)?;
        writeln!(
            md,
            "Demonstrations: {} shuffled, unlabelled pairs.\n",
            t.demo_pairs
        )
        .map_err(w)?;
        writeln!(
            md,
            "| expert | reaches its target | own return | training (s) |\n|---|---|---|---|"
        )
        .map_err(w)?;
        for e in &t.experts {
            writeln!(
                md,
                "| target {} | {:.0} % | {:.2} | {:.0} |",
                e.skill,
                100.0 * e.reached,
                e.own_return,
                e.training_seconds
            )
            .map_err(w)?;
        }
        writeln!(
            md,
            "\n| generator | targets covered | targets reached per test reset | MI / ln k | majority target per intention | mean best normalised return | time (s) |\n|---|---|---|---|---|---|---|"
        )
        .map_err(w)?;
        for v in &t.variants {
            let majority: Vec<String> = v
                .coverage
                .majority
                .iter()
                .map(|m| m.map_or("–".into(), |j| j.to_string()))
                .collect();
            let best: Vec<f64> = v
                .normalised
                .iter()
                .map(|row| row.iter().copied().fold(f64::NEG_INFINITY, f64::max))
                .collect();
            writeln!(
                md,
                "| {} | {} of {k} | {:.0} % | {:.2} | {} | {:.2} | {:.0} |",
                v.variant.name,
                v.coverage.covered,
                100.0 * v.coverage.per_reset,
                v.coverage.normalised_mi,
                majority.join(" "),
                best.iter().sum::<f64>() / best.len().max(1) as f64,
                v.seconds
            )
            .map_err(w)?;
            let name = format!("fig6_3_reacher{k}_{}.png", slug(v));
            plots.push((name.clone(), paths_plot(k, v).into()));
            let curve = format!("fig6_4_reacher{k}_{}.png", slug(v));
            plots.push((curve, curve_plot(&format!("{k} targets"), v).into()));
        }
        for (v, r) in t
            .variants
            .iter()
            .filter_map(|v| v.split.map(|r| (v, r)))
            .filter(|(_, r)| r.split_resets > 0)
        {
            writeln!(
                md,
                "\n{}: the two intentions reach different targets on {} of {} test resets; on those, intention 0's target is the more counter-clockwise one {:.0} % of the time and the nearer one {:.0} %.",
                v.variant.name,
                r.split_resets,
                r.resets,
                100.0 * r.first_turns_ccw,
                100.0 * r.first_nearer
            )
            .map_err(w)?;
        }
        performance_table(&mut md, &t.variants).map_err(w)?;
        writeln!(md).map_err(w)?;
        for v in &t.variants {
            writeln!(
                md,
                "![{}](fig6_3_reacher{k}_{}.png) ![curve](fig6_4_reacher{k}_{}.png)",
                v.variant.name,
                slug(v),
                slug(v)
            )
            .map_err(w)?;
        }
        let diag = format!("diagnostics_reacher{k}.png");
        writeln!(md, "\n![diagnostics]({diag})\n").map_err(w)?;
        plots.push((
            diag,
            diagnostics_plot(&format!("{k} targets"), &t.variants).into(),
        ));
    }
    Ok(Report {
        markdown: md,
        json: json!({
            "experiment": "fig6.3-reacher",
            "budget": budget,
            "seed": seed,
            "seconds": seconds,
            "threads": threads,
            "results": all,
        }),
        plots,
    })
}
