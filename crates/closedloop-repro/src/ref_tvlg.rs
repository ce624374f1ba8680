//! The TVLG comparison on a reference scene (`--scene ref` of Fig. 3.3 left / A.2 and
//! Fig. 3.4): the scene with the author's settings ([`crate::reference`]), all its
//! hand-placed conditions trained together (one TVLG controller and one dynamics prior
//! each), PI2 vs LQR-FLM vs PILQR at 20 rollouts × 20 iterations (and, where asked, PI2 with
//! 10× the rollouts). Measures: each iteration's average final headline distance (the task
//! cost's first term: block–goal, |hinge − target|) over its noisy rollouts, and the final
//! controllers' noise-free episodes with the task's success rule. Where asked (the door) it
//! also trains the MDGPS-PILQR network ([`crate::door_mdgps`]).

use crate::gripper::distance_figure;
use crate::plot::{Series, mean_std};
use crate::report::Report;
use crate::run::{GlobalFamily, RunOptions, make_envs, run_traj, task_cost};
use crate::{Budget, ReproError};
use closedloop_sim::Scene;
use closedloop_traj::eval::{Episode, evaluate};
use closedloop_traj::{Algo, NoisyPolicy, Scheme, TrainConfig};
use serde_json::json;

/// What differs between the reference-scene TVLG experiments.
pub struct RefTvlg {
    /// Experiment name (`fig3.3-gripper`).
    pub experiment: &'static str,
    /// Scene (`gripper_pusher_ref_v1`).
    pub scene: &'static str,
    /// Report title.
    pub title: &'static str,
    /// Plot title per condition (the condition index follows).
    pub plot_title: &'static str,
    /// Plot file prefix (`gripper_ref_condition` → `gripper_ref_condition0.png`).
    pub plot_prefix: &'static str,
    /// y-axis label of the distance curves.
    pub distance_label: &'static str,
    /// The distance in the table header (`final distance (m)`).
    pub distance_column: &'static str,
    /// The success rule, in words.
    pub success: &'static str,
    /// Whether the full budget adds PI2 with 10× the rollouts.
    pub pi2_10x: bool,
    /// Whether to also train and test the MDGPS-PILQR network (the door's Fig. 3.4).
    pub network: bool,
}

/// Runs the experiment; `progress` is told what starts.
pub fn run(
    x: &RefTvlg,
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let start = std::time::Instant::now();
    let iterations = budget.pick(2, 10, 20);
    let samples = budget.pick(4, 10, 20);
    let horizon = budget.pick(Some(20), None, None);
    let seeds = budget.pick(1, 2, 3);
    let mut methods = vec![
        ("PI2", Algo::Pi2, 1),
        ("LQR-FLM", Algo::Lqr, 1),
        ("PILQR", Algo::Pilqr, 1),
    ];
    if budget == Budget::Full && x.pi2_10x {
        methods.push(("PI2 (10x samples)", Algo::Pi2, 10));
    }
    let scene = Scene::load(x.scene)?;
    let mut envs = make_envs(&scene, threads)?;
    let cost = task_cost(&envs[0])?;
    let conditions = envs[0].task().fixed_conditions();
    // curves[method][condition] = per-seed distance curves; noise_free[method] = per-seed
    // noise-free episodes of the final controllers.
    let mut curves = vec![vec![Vec::new(); conditions]; methods.len()];
    let mut noise_free: Vec<Vec<Vec<Episode>>> = vec![Vec::new(); methods.len()];
    let mut results = Vec::new();
    for (mi, &(name, algo, mult)) in methods.iter().enumerate() {
        for s in 0..seeds {
            progress(&format!("{name}, seed {s}"));
            let mut cfg = TrainConfig {
                algo,
                scheme: Scheme::Local,
                samples: samples * mult,
                seed: seed.wrapping_add(1000 * s as u64),
                ..TrainConfig::default()
            };
            crate::reference::apply_reference(&envs[0], &mut cfg)?;
            // The reference's PI2 runs with the same trajectory-optimiser settings.
            cfg.pi2 = cfg.pilqr.pi2;
            let r = run_traj(
                x.scene,
                "thesis",
                cfg,
                iterations,
                &RunOptions {
                    horizon,
                    threads,
                    policy: GlobalFamily::Linear { memory: 0.0 },
                },
            )?;
            for (c, curve) in curves[mi].iter_mut().enumerate() {
                curve.push(
                    r.history
                        .iter()
                        .map(|h| h.final_distance[c])
                        .collect::<Vec<f64>>(),
                );
            }
            let locals: Vec<&dyn NoisyPolicy> = r
                .trainer
                .locals
                .iter()
                .map(|l| &l.controller as &dyn NoisyPolicy)
                .collect();
            let eps = evaluate(
                &mut envs,
                &locals,
                &r.trainer.conditions,
                r.trainer.horizon,
                &cost,
            )?;
            results.push(json!({
                "method": name, "seed": s, "samples_per_iteration": samples * mult,
                "final_distance_per_iteration": r.history.iter().map(|h| &h.final_distance).collect::<Vec<_>>(),
                "success_rate_per_iteration": r.history.iter().map(|h| &h.success_rate).collect::<Vec<_>>(),
                "noise_free": eps,
            }));
            noise_free[mi].push(eps);
        }
    }
    let last = conditions.saturating_sub(1);
    let mut table = format!(
        "| method | rollouts per condition | {} of the last iteration's rollouts, conditions 0–{last} (mean ± std over seeds) | noise-free successes per seed (conditions 0–{last}) | seeds solving all |\n|---|---|---|---|---|\n",
        x.distance_column
    );
    let mut plots = Vec::new();
    let mut series_per_cond: Vec<Vec<Series>> = vec![Vec::new(); conditions];
    for (mi, &(name, _, mult)) in methods.iter().enumerate() {
        let mut cells = Vec::new();
        for c in 0..conditions {
            let (mean, std) = mean_std(&curves[mi][c]);
            cells.push(format!(
                "{:.3} ± {:.3}",
                mean.last().copied().unwrap_or(f64::NAN),
                std.last().copied().unwrap_or(f64::NAN)
            ));
            series_per_cond[c].push(Series {
                name: name.into(),
                x: (1..=mean.len())
                    .map(|i| (i * samples * mult) as f64)
                    .collect(),
                mean,
                std: Some(std),
            });
        }
        let marks: Vec<String> = noise_free[mi]
            .iter()
            .map(|eps| {
                eps.iter()
                    .map(|e| if e.success { '✓' } else { '✗' })
                    .collect()
            })
            .collect();
        let all = noise_free[mi]
            .iter()
            .filter(|eps| eps.iter().all(|e| e.success))
            .count();
        table.push_str(&format!(
            "| {name} | {} | {} | {} | {all}/{} |\n",
            samples * mult * iterations,
            cells.join(", "),
            marks.join(" "),
            marks.len()
        ));
    }
    for (c, series) in series_per_cond.into_iter().enumerate() {
        let title = format!("{}, condition {c}", x.plot_title);
        plots.push((
            format!("{}{c}.png", x.plot_prefix),
            distance_figure(title, x.distance_label, series),
        ));
    }
    let images: String = plots
        .iter()
        .map(|(f, _)| format!("![{f}]({f})\n"))
        .collect();
    let (network_md, network_json) = if x.network {
        let tests = budget.pick(4, 20, 100);
        let (runs, json) = crate::door_mdgps::run(
            iterations, samples, horizon, tests, seeds, seed, threads, progress,
        )?;
        (
            crate::door_mdgps::section(&runs, tests, iterations, samples),
            Some(json),
        )
    } else {
        (String::new(), None)
    };
    let wall = start.elapsed().as_secs_f64();
    let b = format!("{budget:?}").to_lowercase();
    let markdown = format!(
        "# {title}\n\n\
         Command: `closedloop experiment {name} --scene ref --budget {b}` (seed {seed}; \
         {threads} threads, {wall:.0} s).\n\n\
         Protocol ({b} budget): `{scene}` with the reference implementation's settings \
         (docs/results/reference_audit.md), its four conditions trained together, {iterations} \
         iterations × {samples} rollouts per condition, horizon {h}, {seeds} seed(s). Curves: mean ± std \
         over seeds of the average final distance of each iteration's (noisy) rollouts \
         ({label}). Success: the final controller's noise-free episode {success}.\n\n{table}\n{images}\n{network_md}",
        title = x.title,
        name = x.experiment,
        scene = x.scene,
        label = x.distance_label,
        success = x.success,
        h = horizon.map_or("100 (task default)".to_string(), |h| h.to_string()),
    );
    Ok(Report {
        markdown,
        json: json!({"experiment": x.experiment, "scene": x.scene, "budget": budget, "seed": seed,
            "iterations": iterations, "samples": samples, "wall_s": wall, "results": results,
            "network": network_json}),
        plots,
    })
}
