//! Fig. 3.4 (left): MDGPS with PILQR vs LQR-FLM vs PI2 local steps on the door task — local
//! controllers on the four corner conditions, 20 rollouts each per iteration (Appendix
//! A.1.3), the global policy tested after every iteration on random robot positions in the
//! square. The measure is the thesis' one: the minimum hinge angle reached in a test
//! episode (rad, lower is better; −1.0 is the target), averaged over the test episodes.
//! Thesis: only MDGPS-PILQR learns to open the door.
//!
//! Two global-policy families run: linear in the observation, and the thesis' 2×100 ReLU
//! network (closedloop-rl's Burn MLP global policy).

use crate::plot::{LinePlot, Series, mean_std};
use crate::report::Report;
use crate::run::{GlobalFamily, build_conditions, default_variances, make_envs, task_cost};
use crate::{Budget, ReproError};
use closedloop_core::{Env, SeedSeq};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::policy::GlobalPolicy;
use closedloop_traj::{Algo, Condition, Scheme, TrainConfig, Trainer};
use serde_json::json;

/// Mean over `tests` of the smallest hinge angle of a noise-free episode of `pi`.
fn min_hinge(
    env: &mut MujocoEnv,
    pi: &dyn GlobalPolicy,
    tests: &[Condition],
    hinge: usize,
    t: usize,
) -> Result<f64, ReproError> {
    let mut total = 0.0;
    for c in tests {
        let mut obs = c.reset(env)?;
        let mut lowest = obs[hinge];
        for _ in 0..t {
            let step = env
                .step(&pi.mean(&obs))
                .map_err(closedloop_traj::TrajError::from)?;
            obs = step.obs;
            lowest = lowest.min(obs[hinge]);
        }
        total += lowest;
    }
    Ok(total / tests.len().max(1) as f64)
}

/// Runs the experiment; `progress` is told what starts.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let iterations = budget.pick(2, 10, 20);
    let samples = budget.pick(3, 10, 20);
    let horizon = budget.pick(20, 100, 100);
    let seeds = budget.pick(1, 1, 2);
    let n_test = budget.pick(3, 20, 50);
    let methods = [
        ("MDGPS-PILQR", Algo::Pilqr, false),
        ("MDGPS-LQR-FLM", Algo::Lqr, false),
        ("MDGPS-PI2", Algo::Pi2, false),
        ("MDGPS-PILQR (2×100 ReLU)", Algo::Pilqr, true),
        ("MDGPS-LQR-FLM (2×100 ReLU)", Algo::Lqr, true),
        ("MDGPS-PI2 (2×100 ReLU)", Algo::Pi2, true),
    ];
    let scene = Scene::load("door_v1")?;
    let mut envs = make_envs(&scene, threads)?;
    let spec = envs[0].spec().clone();
    let cost = task_cost(&envs[0])?;
    let hinge = spec
        .observation
        .index_of("qpos:hinge")
        .ok_or_else(|| ReproError::Usage("door_v1 has no qpos:hinge".into()))?;
    let (dx, du) = (spec.observation.dim(), spec.action.dim());
    let tests: Vec<Condition> = (0..n_test)
        .map(|i| Condition::from_seed(SeedSeq::new(seed ^ 0xD00B).child(i as u64)))
        .collect();
    let mut series = Vec::new();
    let mut results = Vec::new();
    let mut table = String::from(
        "| method | rollouts | min hinge angle on test positions (rad), mean ± std | opened (< −0.5 rad) |\n|---|---|---|---|\n",
    );
    for (name, algo, mlp) in methods {
        let mut runs = Vec::with_capacity(seeds);
        for s in 0..seeds {
            progress(&format!("{name}, seed {s}"));
            let cfg = TrainConfig {
                algo,
                scheme: Scheme::Mdgps,
                samples,
                init_variance: 1.0,
                init_variance_per_action: Some(default_variances(&spec)),
                seed: seed.wrapping_add(1000 * s as u64),
                ..TrainConfig::default()
            };
            let conds = build_conditions(&mut envs[0], "thesis", cfg.seed)?;
            let family = if mlp {
                GlobalFamily::Mlp {
                    hidden: vec![100, 100],
                }
            } else {
                GlobalFamily::Linear { memory: 0.0 }
            };
            let mut pi = family.build(dx, du, cfg.initial_covariance(du)?, cfg.seed)?;
            let mut tr = Trainer::new(cfg, conds, horizon, dx, &vec![0.0; du])?;
            let mut curve = Vec::with_capacity(iterations);
            for _ in 0..iterations {
                tr.iterate(&mut envs, &cost, Some(pi.as_mut()))?;
                curve.push(min_hinge(
                    &mut envs[0],
                    pi.as_ref(),
                    &tests,
                    hinge,
                    horizon,
                )?);
            }
            runs.push(curve);
        }
        let (mean, std) = mean_std(&runs);
        let last = mean.last().copied().unwrap_or(f64::NAN);
        let last_std = std.last().copied().unwrap_or(f64::NAN);
        let opened = runs
            .iter()
            .filter(|r| r.last().is_some_and(|v| *v < -0.5))
            .count();
        table.push_str(&format!(
            "| {name} | {} | {last:.3} ± {last_std:.3} | {opened}/{seeds} |\n",
            4 * samples * iterations
        ));
        results.push(json!({"method": name, "min_hinge_per_iteration": runs, "final": last, "final_std": last_std}));
        let x = (1..=mean.len()).map(|i| (4 * samples * i) as f64).collect();
        series.push(Series {
            name: name.into(),
            x,
            mean,
            std: Some(std),
        });
    }
    let plot = LinePlot {
        title: "Door opening: MDGPS with PILQR / LQR-FLM / PI2, linear and MLP policies".into(),
        x_label: "# rollouts".into(),
        y_label: "min hinge angle on test positions (rad)".into(),
        series,
        log_x: false,
    };
    let markdown = format!(
        "# Fig. 3.4 (left) — door opening: MDGPS-PILQR vs MDGPS-LQR-FLM vs MDGPS-PI2\n\n\
         Command: `closedloop experiment fig3.4-door --budget {b}` (seed {seed}).\n\n\
         Protocol ({b} budget): local controllers on the 4 corner conditions of the 10 cm \
         square, {samples} rollouts each per iteration, {iterations} iterations, horizon \
         {horizon}, {seeds} seed(s); after every iteration the global policy (linear, or \
         the thesis' 2×100 ReLU network) is run without noise from {n_test} random robot \
         positions and the smallest hinge angle of each episode is averaged (the thesis \
         tested on 100 positions).\n\n\
         {table}\n![door](door_min_angle.png)\n",
        b = format!("{budget:?}").to_lowercase(),
    );
    Ok(Report {
        markdown,
        json: json!({"experiment": "fig3.4-door", "budget": budget, "seed": seed, "results": results}),
        plots: vec![("door_min_angle.png".into(), plot.into())],
    })
}
