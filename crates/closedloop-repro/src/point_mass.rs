//! Fig. 2.6: PI-GPS (PI2 + global policy sampling) vs PI-GPS-W (PI2 weights reused for the
//! global policy) vs REPS on the global policy's samples, on the 2-D point mass, 30 rollouts
//! per iteration (3 new random instances × 10), 50 iterations, each method at its best KL
//! bound from a small grid. Thesis: PI-GPS reaches the lowest cost; with a neural-network
//! policy the other two go unstable, with a linear one they do not.
//!
//! Both global-policy families run: linear in the observation (fitted recursively), the case
//! in which the thesis reports no instability, and the thesis' 2×40 ReLU network (Burn,
//! closedloop-rl's MLP global policy), the case in which it reports PI-GPS-W and REPS going
//! unstable.

use crate::plot::{LinePlot, Series, mean_std};
use crate::report::Report;
use crate::run::{GlobalFamily, RunOptions, run_traj};
use crate::{Budget, ReproError};
use closedloop_traj::{Algo, Scheme, TrainConfig};
use serde_json::json;

/// Runs the experiment; `progress` is told what starts.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let iterations = budget.pick(2, 20, 50);
    let (instances, per) = budget.pick((2, 4), (3, 10), (3, 10));
    let horizon = budget.pick(Some(20), None, None);
    let seeds = budget.pick(1, 2, 3);
    let grid: Vec<f64> = budget.pick(vec![1.0], vec![0.5, 2.0], vec![0.5, 1.0, 2.0]);
    let methods = [
        ("PI-GPS", Scheme::GlobalSampling),
        ("PI-GPS-W", Scheme::GlobalWeighted),
        ("REPS", Scheme::GlobalReps),
    ];
    let mut series: [Vec<Series>; 2] = [Vec::new(), Vec::new()];
    let mut results = Vec::new();
    let mut table = String::from(
        "| method | global policy | KL bound | final cost (mean of last 5 iterations) ± std over seeds |\n|---|---|---|---|\n",
    );
    // The recursive fit's forgetting factor for the linear policy; the thesis' network.
    let families = [
        (GlobalFamily::Linear { memory: 0.9 }, "linear"),
        (
            GlobalFamily::Mlp {
                hidden: vec![40, 40],
            },
            "2×40 ReLU",
        ),
    ];
    for (plot_index, (family, family_name)) in families.iter().enumerate() {
        for (name, scheme) in methods {
            let mut best: Option<(f64, f64, Vec<Vec<f64>>)> = None;
            for &kl in &grid {
                let mut runs = Vec::with_capacity(seeds);
                for s in 0..seeds {
                    progress(&format!("{name} ({family_name}), KL {kl}, seed {s}"));
                    let mut cfg = TrainConfig {
                        algo: Algo::Pi2,
                        scheme,
                        samples: per,
                        init_variance: 0.0,
                        seed: seed.wrapping_add(1000 * s as u64),
                        ..TrainConfig::default()
                    };
                    cfg.pi2.kl_step = kl;
                    cfg.reps.kl_bound = kl;
                    let r = run_traj(
                        "point_mass_v1",
                        &instances.to_string(),
                        cfg,
                        iterations,
                        &RunOptions {
                            horizon,
                            threads,
                            policy: family.clone(),
                        },
                    )?;
                    runs.push(r.history.iter().map(|h| h.mean_cost).collect::<Vec<f64>>());
                }
                let tail = |r: &Vec<f64>| {
                    let k = r.len().clamp(1, 5);
                    r[r.len() - k..].iter().sum::<f64>() / k as f64
                };
                let finals: Vec<f64> = runs.iter().map(tail).collect();
                let m = finals.iter().sum::<f64>() / finals.len() as f64;
                let sd = (finals.iter().map(|f| (f - m).powi(2)).sum::<f64>()
                    / finals.len() as f64)
                    .sqrt();
                table.push_str(&format!(
                    "| {name} | {family_name} | {kl} | {m:.3} ± {sd:.3} |\n"
                ));
                results.push(json!({"method": name, "policy": family_name, "kl": kl, "cost_per_iteration": runs, "final": m, "final_std": sd}));
                if best.as_ref().is_none_or(|(b, _, _)| m < *b) {
                    best = Some((m, kl, runs));
                }
            }
            let (_, kl, runs) = best.expect("grid is not empty");
            let (mean, std) = mean_std(&runs);
            series[plot_index].push(Series {
                name: format!("{name} (KL {kl})"),
                x: (0..mean.len()).map(|i| i as f64).collect(),
                mean,
                std: Some(std),
            });
        }
    }
    let [linear_series, mlp_series] = series;
    let plot = |title: &str, series: Vec<Series>| LinePlot {
        title: format!("Point mass: PI-GPS vs PI-GPS-W vs REPS ({title})"),
        x_label: "iteration".into(),
        y_label: "cost ± std".into(),
        series,
        log_x: false,
    };
    let markdown = format!(
        "# Fig. 2.6 — point mass: PI-GPS vs PI-GPS-W vs REPS\n\n\
         Command: `closedloop experiment fig2.6-point-mass --budget {b}` (seed {seed}).\n\n\
         Protocol ({b} budget): {iterations} iterations; each draws {instances} new random \
         instances (start and target) and runs the noisy global policy {per} times on each; \
         horizon {h}; {seeds} seed(s); KL grid {grid:?} per method, the best (lowest final \
         cost) plotted. Global policies: linear in the 6-D observation, fitted recursively \
         (forgetting factor 0.9 per iteration, as incremental training would), and the \
         thesis' 2×40 ReLU network (Burn, Adam, warm-started every iteration).\n\n{table}\n\
         ![linear](point_mass_cost.png)\n\n![mlp](point_mass_cost_mlp.png)\n",
        b = format!("{budget:?}").to_lowercase(),
        h = horizon.map_or("100 (task default)".to_string(), |h| h.to_string()),
    );
    Ok(Report {
        markdown,
        json: json!({"experiment": "fig2.6-point-mass", "budget": budget, "seed": seed, "results": results}),
        plots: vec![
            (
                "point_mass_cost.png".into(),
                plot("linear global policy", linear_series).into(),
            ),
            (
                "point_mass_cost_mlp.png".into(),
                plot("2×40 ReLU global policy", mlp_series).into(),
            ),
        ],
    })
}
