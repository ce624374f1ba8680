//! Sec. 7.4.3 / Fig. 7.4 right / Fig. 7.5, and Sec. 7.4.5: SimOpt on `drawer_v1` against a
//! "real" scene whose cabinet stands 15 cm (and 22 cm) to the side of the source scene's.
//!
//! Part 1: p_0 = N(0, (2 cm)²) over the cabinet's lateral position; each SimOpt iteration
//! trains PPO on p_i (warm-started after the first), runs 3 real rollouts, and makes REPS
//! updates of p from them with the Table A.3 discrepancy (joint angles 0.5, handle position
//! 1.0). Reported: p per update, and the real success of the policy trained on each p_i —
//! the number of SimOpt iterations until it opens the real drawer (thesis: 3 for 15 cm, 5
//! for 22 cm). Iteration 0's policy is plain domain randomisation on p_0.
//!
//! Part 2 (Sec. 7.4.5): the handle's x hidden from the discrepancy (and, harder, the whole
//! handle: joint angles only); one set of updates from the same real rollouts with
//! closed-loop policy rollouts and with open-loop replay of the real actions — how far each
//! moves p towards the real cabinet.

use crate::drawer_dr::drawer_ppo;
use crate::plot::{LinePlot, Series};
use crate::{Budget, Report, ReproError};
use closedloop_sim::{Override, Scene};
use closedloop_sim2real::presets::{drawer_cabinet_x, drawer_observed};
use closedloop_sim2real::{
    ParamDistribution, ParamSpace, Reality, RolloutMode, SceneReality, SimOpt, SimOptConfig,
};

struct Sizes {
    iterations: usize,
    rl_first: usize,
    rl_warm: usize,
    updates: usize,
    samples: usize,
    agents: usize,
}

fn reality(scene: &Scene, x: f64) -> Result<SceneReality, ReproError> {
    let o: Override = format!("body.pos:cabinet={x},0.85,0")
        .parse()
        .map_err(ReproError::Sim)?;
    Ok(SceneReality::new(scene.clone(), vec![o])?)
}

fn config(z: &Sizes, observed: Vec<(String, f64)>, mode: RolloutMode, seed: u64) -> SimOptConfig {
    SimOptConfig {
        iterations: z.iterations,
        rl_iterations_first: z.rl_first,
        rl_iterations_warm: z.rl_warm,
        real_episodes: 3,
        updates_per_iteration: z.updates,
        samples_per_update: z.samples,
        observed,
        mode,
        ppo: drawer_ppo(z.agents, seed),
        seed,
        ..SimOptConfig::default()
    }
}

/// Runs the experiment.
pub fn run(
    budget: Budget,
    seed: u64,
    _threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let z = Sizes {
        iterations: budget.pick(2, 4, 6),
        rl_first: budget.pick(2, 60, 100),
        rl_warm: budget.pick(1, 20, 30),
        updates: budget.pick(2, 10, 10),
        samples: budget.pick(8, 100, 100),
        agents: budget.pick(4, 32, 32),
    };
    let offsets: Vec<f64> = budget.pick(vec![0.15], vec![0.15], vec![0.15, 0.22]);
    let scene = Scene::load("drawer_v1")?;
    let space = ParamSpace::new(drawer_cabinet_x(), &scene)?;
    let p0 = ParamDistribution::diagonal(&[0.0], &[0.02])?;
    let mut plots: Vec<(String, crate::Figure)> = Vec::new();
    let mut results = Vec::new();
    let mut success_series = Vec::new();
    let mut table = String::from(
        "| real cabinet x | SimOpt iteration | trained on (mean ± std) | real success | real return | mean D first → last update |\n|---|---|---|---|---|---|\n",
    );
    let mut solved_at = Vec::new();
    for &x in &offsets {
        let mut real = reality(&scene, x)?;
        let cfg = config(&z, drawer_observed(true), RolloutMode::ClosedLoop, seed);
        let mut opt = SimOpt::new(cfg, scene.clone(), space.clone(), Vec::new(), p0.clone())?;
        let started = std::time::Instant::now();
        let (mut trace_m, mut trace_s) = (vec![p0.mean[0]], vec![p0.std()[0]]);
        let mut succ = Vec::new();
        let mut records = Vec::new();
        for i in 0..z.iterations {
            progress(&format!("SimOpt, real cabinet at x = {x} m: iteration {i}"));
            let r = opt.iteration(&mut real, &mut |_| {})?;
            for u in &r.updates {
                trace_m.push(u.distribution.mean[0]);
                trace_s.push(u.distribution.std()[0]);
            }
            let s = r.real_success.unwrap_or(f64::NAN);
            succ.push(s);
            table.push_str(&format!(
                "| {:.0} cm | {i} | {:.3} ± {:.3} m | {:.0}% | {:.2} | {:.3} → {:.3} |\n",
                100.0 * x,
                r.trained_on.mean[0],
                r.trained_on.std()[0],
                100.0 * s,
                r.real_return.unwrap_or(f64::NAN),
                r.updates.first().map_or(f64::NAN, |u| u.mean_cost),
                r.updates.last().map_or(f64::NAN, |u| u.mean_cost),
            ));
            records.push(serde_json::to_value(&r)?);
        }
        let wall = started.elapsed().as_secs_f64();
        let first = succ.iter().position(|s| *s >= 2.0 / 3.0);
        solved_at.push((x, first, wall));
        let n = trace_m.len();
        plots.push((
            format!("simopt_{:.0}cm.png", 100.0 * x),
            LinePlot {
                title: format!(
                    "SimOpt: cabinet x distribution, real cabinet at {:.0} cm",
                    100.0 * x
                ),
                x_label: "REPS update".into(),
                y_label: "cabinet x (m), mean ± std".into(),
                series: vec![
                    Series {
                        name: "p(cabinet x)".into(),
                        x: (0..n).map(|i| i as f64).collect(),
                        mean: trace_m.clone(),
                        std: Some(trace_s.clone()),
                    },
                    Series {
                        name: "real cabinet x".into(),
                        x: vec![0.0, (n - 1) as f64],
                        mean: vec![x, x],
                        std: None,
                    },
                ],
                log_x: false,
            }
            .into(),
        ));
        success_series.push(Series {
            name: format!("real cabinet at {:.0} cm", 100.0 * x),
            x: (0..succ.len()).map(|i| i as f64).collect(),
            mean: succ.clone(),
            std: None,
        });
        results.push(serde_json::json!({
            "method": format!("real cabinet at {:.0} cm", 100.0 * x),
            "real_cabinet_x_m": x,
            "real_success": succ,
            "first_successful_iteration": first,
            "distribution_mean": trace_m,
            "distribution_std": trace_s,
            "iterations": records,
            "wall_s": wall,
        }));
    }
    plots.push((
        "real_success.png".into(),
        LinePlot {
            title: "Policy trained on p_i, run in the real scene".into(),
            x_label: "SimOpt iteration i".into(),
            y_label: "real success rate (3 rollouts)".into(),
            series: success_series,
            log_x: false,
        }
        .into(),
    ));
    // Part 2: partial observations, closed- vs open-loop, same policy and real rollouts.
    progress("hidden handle x: closed vs open loop");
    let x = offsets[0];
    let mut real = reality(&scene, x)?;
    let mut closed = SimOpt::new(
        config(&z, drawer_observed(false), RolloutMode::ClosedLoop, seed),
        scene.clone(),
        space.clone(),
        Vec::new(),
        p0.clone(),
    )?;
    closed.train(z.rl_first, &mut |_| {})?;
    let all: Vec<String> = drawer_observed(true).into_iter().map(|(n, _)| n).collect();
    let mut policy = closed
        .take_policy()
        .ok_or_else(|| ReproError::Usage("no policy".into()))?;
    let eps_all = real.rollouts(&mut policy, &all, 3, seed)?;
    let joints_only: Vec<(String, f64)> = drawer_observed(true)
        .into_iter()
        .filter(|(n, _)| n.starts_with("qpos:"))
        .collect();
    let mut hidden_series = Vec::new();
    let mut hidden = Vec::new();
    for (variant, observed) in [
        ("handle x hidden", drawer_observed(false)),
        ("joint angles only", joints_only),
    ] {
        let keep: Vec<usize> = observed
            .iter()
            .filter_map(|(n, _)| all.iter().position(|m| m == n))
            .collect();
        let eps: Vec<_> = eps_all
            .iter()
            .map(|e| {
                let mut e = e.clone();
                e.observations = e
                    .observations
                    .iter()
                    .map(|o| keep.iter().map(|&k| o[k]).collect())
                    .collect();
                e
            })
            .collect();
        for (label, mode) in [
            ("closed loop", RolloutMode::ClosedLoop),
            ("open loop", RolloutMode::OpenLoop),
        ] {
            let mut opt = SimOpt::new(
                config(&z, observed.clone(), mode, seed),
                scene.clone(),
                space.clone(),
                Vec::new(),
                p0.clone(),
            )?;
            let ups = opt.fit(&eps, &mut policy, seed, &mut |_| {})?;
            let mut m = vec![p0.mean[0]];
            m.extend(ups.iter().map(|u| u.distribution.mean[0]));
            let mut sd = vec![p0.std()[0]];
            sd.extend(ups.iter().map(|u| u.distribution.std()[0]));
            hidden.push(
                serde_json::json!({ "observed": variant, "mode": label, "mean": m, "std": sd }),
            );
            hidden_series.push(Series {
                name: format!("{variant}, {label}"),
                x: (0..m.len()).map(|i| i as f64).collect(),
                mean: m,
                std: Some(sd),
            });
        }
    }
    plots.push((
        "hidden_x.png".into(),
        LinePlot {
            title: format!(
                "Partial observations in D; real cabinet at {:.0} cm",
                100.0 * x
            ),
            x_label: "REPS update".into(),
            y_label: "cabinet x (m), mean ± std".into(),
            series: hidden_series,
            log_x: false,
        }
        .into(),
    ));
    let solved: Vec<String> = solved_at
        .iter()
        .map(|(x, f, w)| match f {
            Some(i) => format!("- real cabinet at {:.0} cm: the policy trained on p_{i} opens the real drawer in ≥ 2 of 3 rollouts (wall time of all {} iterations: {w:.0} s)", 100.0 * x, z.iterations),
            None => format!("- real cabinet at {:.0} cm: no policy opened the real drawer in {} iterations ({w:.0} s)", 100.0 * x, z.iterations),
        })
        .collect();
    let hidden_lines: Vec<String> = hidden
        .iter()
        .map(|h| {
            let last = |k: &str| {
                h[k].as_array()
                    .and_then(|a| a.last())
                    .and_then(|v| v.as_f64())
                    .unwrap_or(f64::NAN)
            };
            format!(
                "| {} | {} | {:.3} ± {:.3} m |",
                h["observed"].as_str().unwrap_or(""),
                h["mode"].as_str().unwrap_or(""),
                last("mean"),
                last("std")
            )
        })
        .collect();
    let markdown = format!(
        "# SimOpt on drawer opening (thesis Sec. 7.4.3, Fig. 7.4 right, Fig. 7.5, Sec. 7.4.5)\n\n\
         Budget `{}`: {} SimOpt iterations; PPO {} iterations first, {} warm-started, {} agents × 100 steps; \
         3 real rollouts; {} REPS updates × {} parameter samples per iteration; p_0 = N(0, (2 cm)²).\n\n\
         {}\n\n{table}\n\
         ![distribution, 15 cm](simopt_15cm.png)\n\n![real success](real_success.png)\n\n\
         ## Partial observations: closed vs open loop (Sec. 7.4.5)\n\n\
         Same policy (trained on p_0) and the same 3 real rollouts (real cabinet at {x} m); {} updates each \
         from p_0; the distribution after the last update:\n\n\
         | observed in D | simulated rollouts | cabinet x |\n|---|---|---|\n{}\n\n![partial observations](hidden_x.png)\n",
        budget.pick("tiny", "small", "full"),
        z.iterations,
        z.rl_first,
        z.rl_warm,
        z.agents,
        z.updates,
        z.samples,
        solved.join("\n"),
        z.updates,
        hidden_lines.join("\n"),
    );
    Ok(Report {
        markdown,
        json: serde_json::json!({
            "experiment": "fig7.4-drawer-simopt",
            "budget": budget.pick("tiny", "small", "full"),
            "results": results,
            "partial_observations": hidden,
        }),
        plots,
    })
}
