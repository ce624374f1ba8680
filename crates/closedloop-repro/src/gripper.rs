//! Fig. 3.3 (left) and Fig. A.2: PI2 vs LQR-FLM vs PILQR on the gripper pusher, one TVLG
//! controller per condition of Fig. A.1, 20 rollouts per iteration for 20 iterations
//! (Appendix A.1.3), plus PI2 with 10× the rollouts (Appendix A.1.4). The measure is the
//! average final block–goal distance of each iteration's rollouts against the number of
//! rollouts used. Thesis: only PILQR solves the hard condition (Fig. A.1 top left, our
//! condition 0); LQR-FLM matches it on the easy ones; PI2 needs ~10× the samples.

use crate::plot::{LinePlot, Series, mean_std};
use crate::report::Report;
use crate::run::{GlobalFamily, RunOptions, run_traj};
use crate::{Budget, ReproError};
use closedloop_traj::{Algo, Scheme, TrainConfig};
use serde_json::json;

struct Method {
    name: &'static str,
    algo: Algo,
    samples: usize,
}

/// Runs the experiment; `progress` is told what starts.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let iterations = budget.pick(2, 10, 20);
    let samples = budget.pick(4, 10, 20);
    let horizon = budget.pick(Some(20), None, None);
    let seeds = budget.pick(1, 2, 3);
    let conditions: Vec<usize> = budget.pick(vec![0], vec![0, 1], vec![0, 1, 2, 3]);
    let mut methods = vec![
        Method {
            name: "PI2",
            algo: Algo::Pi2,
            samples,
        },
        Method {
            name: "LQR-FLM",
            algo: Algo::Lqr,
            samples,
        },
        Method {
            name: "PILQR",
            algo: Algo::Pilqr,
            samples,
        },
    ];
    if budget == Budget::Full {
        methods.push(Method {
            name: "PI2 (10x samples)",
            algo: Algo::Pi2,
            samples: 10 * samples,
        });
    }
    let mut plots: Vec<(String, crate::Figure)> = Vec::new();
    let mut table = String::from(
        "| condition | method | rollouts | final distance (m), mean ± std | solved (< 0.05 m) |\n|---|---|---|---|---|\n",
    );
    let mut results = Vec::new();
    for &c in &conditions {
        let mut series = Vec::new();
        for m in &methods {
            let mut runs = Vec::with_capacity(seeds);
            for s in 0..seeds {
                progress(&format!("condition {c}, {}, seed {s}", m.name));
                let cfg = TrainConfig {
                    algo: m.algo,
                    scheme: Scheme::Local,
                    samples: m.samples,
                    init_variance: 0.0,
                    seed: seed.wrapping_add(1000 * s as u64),
                    ..TrainConfig::default()
                };
                let r = run_traj(
                    "gripper_pusher_v1",
                    &format!("thesis:{c}"),
                    cfg,
                    iterations,
                    &RunOptions {
                        horizon,
                        threads,
                        policy: GlobalFamily::Linear { memory: 0.0 },
                    },
                )?;
                runs.push(
                    r.history
                        .iter()
                        .map(|h| h.final_distance[0])
                        .collect::<Vec<f64>>(),
                );
            }
            let (mean, std) = mean_std(&runs);
            let x: Vec<f64> = (1..=mean.len()).map(|i| (i * m.samples) as f64).collect();
            let last = mean.last().copied().unwrap_or(f64::NAN);
            let last_std = std.last().copied().unwrap_or(f64::NAN);
            let solved = runs
                .iter()
                .filter(|r| r.last().is_some_and(|d| *d < 0.05))
                .count();
            table.push_str(&format!(
                "| {c} | {} | {} | {last:.3} ± {last_std:.3} | {solved}/{seeds} |\n",
                m.name,
                m.samples * iterations
            ));
            results.push(json!({"condition": c, "method": m.name, "samples_per_iteration": m.samples,
                "final_distance_per_iteration": runs, "final": last, "final_std": last_std, "solved_runs": solved}));
            series.push(Series {
                name: m.name.into(),
                x,
                mean,
                std: Some(std),
            });
        }
        plots.push((
            format!("gripper_condition{c}.png"),
            distance_figure(
                format!(
                    "Gripper pusher, condition {c}{}",
                    if c == 0 || c == 2 { " (hard)" } else { "" }
                ),
                "avg final block-goal distance (m)",
                series,
            ),
        ));
    }
    let images: String = plots
        .iter()
        .map(|(f, _)| format!("![{f}]({f})\n"))
        .collect();
    let markdown = format!(
        "# Fig. 3.3 (left) / Fig. A.2 — gripper pusher: PI2 vs LQR-FLM vs PILQR\n\n\
         Command: `closedloop experiment fig3.3-gripper --budget {b}` (seed {seed}).\n\n\
         Protocol ({b} budget): {iterations} iterations × {samples} rollouts per condition, \
         horizon {h}, {seeds} seed(s), conditions {conditions:?} of our reconstruction of \
         Fig. A.1 (`THESIS_CONDITIONS` in closedloop-sim; 0 and 2 are the hard ones), one \
         TVLG controller per condition from K = 0, k = 0, C = diag((0.3·half range)²) per action. Curves: mean ± std over \
         seeds of the average final block–goal distance of each iteration's rollouts.\n\n\
         {table}\n{images}",
        b = format!("{budget:?}").to_lowercase(),
        h = horizon.map_or("100 (task default)".to_string(), |h| h.to_string()),
    );
    Ok(Report {
        markdown,
        json: json!({"experiment": "fig3.3-gripper", "budget": budget, "seed": seed, "iterations": iterations,
            "conditions": conditions, "results": results}),
        plots,
    })
}

/// One condition's learning curves: the average final distance (`y_label`) of each
/// iteration's rollouts against the rollouts used (also the reference-scene variants').
pub(crate) fn distance_figure(title: String, y_label: &str, series: Vec<Series>) -> crate::Figure {
    LinePlot {
        title,
        x_label: "# rollouts".into(),
        y_label: y_label.into(),
        series,
        log_x: false,
    }
    .into()
}
