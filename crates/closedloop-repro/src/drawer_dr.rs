//! Fig. 7.4 left (thesis Sec. 7.4.3): plain domain randomisation of the cabinet's lateral
//! position in `drawer_v1`, σ from 2 cm to 10 cm — PPO's training reward per iteration and
//! the trained policy's success on the randomised scene and on the nominal one.
//!
//! Settings: PPO with Table A.3's step size, KL target and epochs, a 2×64 tanh policy (as
//! the thesis), 32 agents × one 100-step episode per iteration (the thesis: 400 agents ×
//! 151 steps) on this 2-core machine.

use crate::plot::{LinePlot, Series};
use crate::{Budget, Report, ReproError};
use closedloop_rl::PpoConfig;
use closedloop_rl::eval::{EvalSummary, evaluate};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_sim2real::presets::drawer_cabinet_x;
use closedloop_sim2real::{
    ParamDistribution, ParamSpace, Randomization, RandomizedEnv, train_randomized,
};
use std::sync::Arc;

/// PPO settings of the drawer reproductions (Table A.3 with CPU-sized agent counts).
pub fn drawer_ppo(agents: usize, seed: u64) -> PpoConfig {
    PpoConfig {
        agents,
        steps_per_agent: 100,
        seed,
        ..PpoConfig::drawer()
    }
}

/// Summary of `episodes` deterministic episodes of `policy`.
pub fn success<E: closedloop_core::Env + Send>(
    policy: &closedloop_sim2real::MeanPolicy,
    envs: &mut [E],
    episodes: usize,
    seed: u64,
) -> Result<EvalSummary, ReproError> {
    let eps = evaluate(
        &policy.model,
        &policy.normalizer,
        envs,
        episodes,
        seed,
        None,
    )?;
    Ok(EvalSummary::of(&eps))
}

/// Runs the experiment.
pub fn run(
    budget: Budget,
    seed: u64,
    _threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let sigmas: Vec<f64> = budget.pick(
        vec![0.02, 0.1],
        vec![0.02, 0.06, 0.1],
        vec![0.02, 0.04, 0.06, 0.08, 0.10],
    );
    let iterations = budget.pick(2, 60, 200);
    let agents = budget.pick(4, 32, 32);
    let seeds = budget.pick(1, 1, 2);
    let eval_episodes = budget.pick(2, 16, 50);
    let scene = Scene::load("drawer_v1")?;
    let space = ParamSpace::new(drawer_cabinet_x(), &scene)?;
    let mut series = Vec::new();
    let mut results = Vec::new();
    let mut table = String::from(
        "| σ of cabinet x | final training return | success, randomised | success, nominal (x = 0) | wall time |\n|---|---|---|---|---|\n",
    );
    for &sigma in &sigmas {
        let mut curves: Vec<Vec<f64>> = Vec::new();
        let (mut s_rand, mut s_nom, mut finals) = (Vec::new(), Vec::new(), Vec::new());
        let started = std::time::Instant::now();
        for k in 0..seeds {
            progress(&format!("domain randomisation σ = {sigma} m, seed {k}"));
            let source = Arc::new(Randomization {
                scene: scene.clone(),
                space: space.clone(),
                distribution: ParamDistribution::diagonal(&[0.0], &[sigma])?,
                fixed: Vec::new(),
            });
            let cfg = drawer_ppo(agents, seed + k as u64);
            let trained =
                train_randomized(Arc::clone(&source), cfg, None, iterations, &mut |_, _| {})?;
            curves.push(trained.stats.iter().map(|s| s.mean_return).collect());
            finals.push(trained.stats.last().map_or(f64::NAN, |s| s.mean_return));
            let mut rand_envs: Vec<RandomizedEnv> = (0..2)
                .map(|_| RandomizedEnv::new(Arc::clone(&source)))
                .collect::<Result<_, _>>()?;
            let mut nominal: Vec<MujocoEnv> = (0..2)
                .map(|_| MujocoEnv::new(&scene, &[]))
                .collect::<Result<_, _>>()?;
            s_rand.push(
                success(
                    &trained.policy,
                    &mut rand_envs,
                    eval_episodes,
                    seed ^ 0xE7A1,
                )?
                .success_rate,
            );
            s_nom.push(
                success(&trained.policy, &mut nominal, eval_episodes, seed ^ 0xE7A1)?.success_rate,
            );
        }
        let wall = started.elapsed().as_secs_f64();
        let (m, sd) = scalar_mean_std(&finals);
        let n = iterations;
        let mean_curve: Vec<f64> = (0..n)
            .map(|i| curves.iter().map(|c| c[i]).sum::<f64>() / curves.len() as f64)
            .collect();
        series.push(Series {
            name: format!("σ = {:.0} cm", 100.0 * sigma),
            x: (0..n).map(|i| i as f64).collect(),
            mean: mean_curve,
            std: None,
        });
        let avg = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        table.push_str(&format!(
            "| σ = {:.0} cm | {m:.2} ± {sd:.2} | {:.0}% | {:.0}% | {wall:.0} s |\n",
            100.0 * sigma,
            100.0 * avg(&s_rand),
            100.0 * avg(&s_nom)
        ));
        results.push(serde_json::json!({
            "method": format!("σ = {:.0} cm", 100.0 * sigma),
            "sigma_m": sigma,
            "final_return": finals,
            "success_randomized": s_rand,
            "success_nominal": s_nom,
            "curves": curves,
            "wall_s": wall,
        }));
    }
    let markdown = format!(
        "# Fig. 7.4 left: domain randomisation of the cabinet position (`drawer_v1`)\n\n\
         Budget `{}`: PPO for {iterations} iterations × {agents} agents × 100 steps per σ, {seeds} seed(s), \
         success measured on {eval_episodes} deterministic episodes.\n\n{table}\n\
         ![training reward](training.png)\n\n\
         The thesis reports that only σ = 2 cm learns to open the drawer; the others reach the handle \
         but stay conservative. See `docs/results/simopt.md` for the comparison with what is measured here.\n",
        budget.pick("tiny", "small", "full")
    );
    Ok(Report {
        markdown,
        json: serde_json::json!({ "experiment": "fig7.4-drawer-dr", "budget": budget.pick("tiny", "small", "full"), "results": results }),
        plots: vec![(
            "training.png".into(),
            LinePlot {
                title: "PPO with cabinet-x randomisation (drawer_v1)".into(),
                x_label: "PPO iteration".into(),
                y_label: "mean episode return".into(),
                series,
                log_x: false,
            }
            .into(),
        )],
    })
}

/// Mean and (population) standard deviation.
pub fn scalar_mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len().max(1) as f64;
    let m = v.iter().sum::<f64>() / n;
    (
        m,
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt(),
    )
}
