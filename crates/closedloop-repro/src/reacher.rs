//! Fig. 3.3 (right): MDGPS with LQR-FLM / PILQR / PI2 local steps on the reacher against
//! model-free policy search (PPO and TRPO from closedloop-rl) training a neural policy
//! directly. Protocol of Sec. 3.6.1 / Appendix A.1.3: one TVLG controller per each of 16
//! fixed random conditions (initial arm configuration and target), 3 rollouts per condition
//! per iteration, 10 iterations, and a 2×32 ReLU MLP global policy fitted to the local
//! controllers with no extra samples. The measure is the thesis' one: the final distance from
//! the fingertip to the target of noise-free episodes of the (global) policy from 300 random
//! test conditions, against the number of training episodes, on a log x axis.
//!
//! Not the thesis': DDPG is not implemented (PPO stands in as the second model-free
//! baseline), and the model-free budget is smaller than its 72 000 TRPO episodes on the
//! `full` budget (see the report).

use crate::plot::{LinePlot, Series, mean_std};
use crate::reacher_eval::{FinalDistance, episodes_to_reach, log_schedule};
use crate::report::Report;
use crate::run::{GlobalFamily, make_envs, task_cost};
use crate::{Budget, ReproError};
use closedloop_core::{Env, SeedSeq};
use closedloop_nets::Backend;
use closedloop_rl::eval::act;
use closedloop_rl::{Ppo, PpoConfig, Trpo, TrpoConfig};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::{Algo, Condition, Scheme, TrainConfig, Trainer};
use serde_json::json;

/// Initial TVLG variance per action (controls in ±1, gear 200): the best of {0.001, 0.003,
/// 0.01, 0.03, 0.1} for MDGPS-LQR-FLM on 16 training conditions (seed 0,
/// `closedloop train traj --algo lqr --mdgps --policy mlp --policy-hidden 32,32
/// --conditions 16 --samples 3 --iterations 10 --init-variance V`, then `closedloop eval`).
const INIT_VARIANCE: f64 = 0.03;

/// Sizes of one budget.
struct Protocol {
    conditions: usize,
    samples: usize,
    iterations: usize,
    seeds: usize,
    tests: usize,
    agents: usize,
    steps: usize,
    model_free_iterations: usize,
}

impl Protocol {
    fn of(budget: Budget) -> Self {
        Self {
            conditions: budget.pick(2, 16, 16),
            samples: budget.pick(2, 3, 3),
            iterations: budget.pick(2, 6, 10),
            seeds: budget.pick(1, 1, 3),
            tests: budget.pick(4, 50, 300),
            agents: budget.pick(2, 8, 16),
            steps: budget.pick(50, 250, 250),
            model_free_iterations: budget.pick(2, 40, 250),
        }
    }
}

/// One method's curves over seeds: (episodes, mean final distance) per evaluation.
struct Curves {
    name: String,
    x: Vec<f64>,
    runs: Vec<Vec<f64>>,
}

fn mdgps(
    algo: Algo,
    p: &Protocol,
    seed: u64,
    envs: &mut [MujocoEnv],
    (eval, eval_env): (&mut FinalDistance, &mut MujocoEnv),
) -> Result<Vec<f64>, ReproError> {
    let spec = envs[0].spec().clone();
    let cost = task_cost(&envs[0])?;
    let (dx, du) = (spec.observation.dim(), spec.action.dim());
    let horizon = spec.max_episode_steps;
    let cfg = TrainConfig {
        algo,
        scheme: Scheme::Mdgps,
        samples: p.samples,
        init_variance: INIT_VARIANCE,
        seed,
        ..TrainConfig::default()
    };
    let seeds = SeedSeq::new(seed ^ 0x5EAC_4E55);
    let conds: Vec<Condition> = (0..p.conditions)
        .map(|m| Condition::from_seed(seeds.child(m as u64)))
        .collect();
    let mut pi = GlobalFamily::Mlp {
        hidden: vec![32, 32],
    }
    .build(dx, du, cfg.initial_covariance(du)?, seed)?;
    let mut tr = Trainer::new(cfg, conds, horizon, dx, &vec![0.0; du])?;
    let mut curve = Vec::with_capacity(p.iterations);
    for _ in 0..p.iterations {
        tr.iterate(envs, &cost, Some(pi.as_mut()))?;
        curve.push(eval.measure(eval_env, &mut |o| Ok(pi.mean(o)))?);
    }
    Ok(curve)
}

/// PPO or TRPO on randomised episodes, evaluated at the log-spaced `schedule` of iterations.
fn model_free(
    ppo: bool,
    p: &Protocol,
    seed: u64,
    envs: &mut [MujocoEnv],
    (eval, eval_env): (&mut FinalDistance, &mut MujocoEnv),
    schedule: &[usize],
) -> Result<Vec<f64>, ReproError> {
    let spec = envs[0].spec().clone();
    let (dx, du) = (spec.observation.dim(), spec.action.dim());
    enum Learner {
        Ppo(Box<Ppo>),
        Trpo(Box<Trpo>),
    }
    let mut learner = if ppo {
        let cfg = PpoConfig {
            agents: p.agents,
            steps_per_agent: p.steps,
            seed,
            ..PpoConfig::default()
        };
        Learner::Ppo(Box::new(Ppo::new(cfg, dx, du, Backend::Flex)?))
    } else {
        let cfg = TrpoConfig {
            agents: p.agents,
            steps_per_agent: p.steps,
            seed,
            ..TrpoConfig::default()
        };
        Learner::Trpo(Box::new(Trpo::new(cfg, dx, du, Backend::Flex)?))
    };
    let mut curve = Vec::with_capacity(schedule.len());
    for it in 1..=p.model_free_iterations {
        match &mut learner {
            Learner::Ppo(l) => {
                l.iteration(&mut envs[..p.agents])?;
            }
            Learner::Trpo(l) => {
                l.iteration(&mut envs[..p.agents])?;
            }
        }
        if schedule.contains(&it) {
            let (model, norm) = match &learner {
                Learner::Ppo(l) => (l.model(), l.normalizer().clone()),
                Learner::Trpo(l) => (l.model(), l.normalizer().clone()),
            };
            curve.push(eval.measure(eval_env, &mut |o| Ok(act(&model, &norm, o)?))?);
        }
    }
    Ok(curve)
}

/// Runs the experiment on `scene_name` (`reacher_v1`, or `reacher_ref_v1` for
/// `--scene ref`); `progress` is told what starts.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    scene_name: &str,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let p = Protocol::of(budget);
    let scene = Scene::load(scene_name)?;
    // The learners' agents keep their episodes running across iterations, so evaluation
    // gets an environment of its own (the last one).
    let mut envs = make_envs(&scene, threads.max(p.agents) + 1)?;
    let mut eval_env = envs
        .pop()
        .ok_or_else(|| ReproError::Usage("no environment".into()))?;
    let horizon = envs[0].spec().max_episode_steps;
    let tests: Vec<Condition> = (0..p.tests)
        .map(|i| Condition::from_seed(SeedSeq::new(seed ^ 0x7E57).child(i as u64)))
        .collect();
    let mut eval = FinalDistance::new(task_cost(&envs[0])?, tests, horizon)?;
    let mut methods: Vec<Curves> = Vec::new();
    let mdgps_x: Vec<f64> = (1..=p.iterations)
        .map(|i| (i * p.conditions * p.samples) as f64)
        .collect();
    for (name, algo) in [
        ("MDGPS-LQR-FLM", Algo::Lqr),
        ("MDGPS-PILQR", Algo::Pilqr),
        ("MDGPS-PI2", Algo::Pi2),
    ] {
        let mut runs = Vec::with_capacity(p.seeds);
        for s in 0..p.seeds {
            progress(&format!("{name}, seed {s}"));
            let threads = threads.max(1).min(envs.len());
            runs.push(mdgps(
                algo,
                &p,
                seed.wrapping_add(1000 * s as u64),
                &mut envs[..threads],
                (&mut eval, &mut eval_env),
            )?);
        }
        methods.push(Curves {
            name: name.into(),
            x: mdgps_x.clone(),
            runs,
        });
    }
    let schedule = log_schedule(p.model_free_iterations);
    let episodes_per_iteration = p.agents * p.steps / horizon;
    let mf_x: Vec<f64> = schedule
        .iter()
        .map(|i| (i * episodes_per_iteration) as f64)
        .collect();
    for (name, ppo) in [("PPO", true), ("TRPO", false)] {
        let mut runs = Vec::with_capacity(p.seeds);
        for s in 0..p.seeds {
            progress(&format!("{name}, seed {s}"));
            runs.push(model_free(
                ppo,
                &p,
                seed.wrapping_add(1000 * s as u64),
                &mut envs,
                (&mut eval, &mut eval_env),
                &schedule,
            )?);
        }
        methods.push(Curves {
            name: name.into(),
            x: mf_x.clone(),
            runs,
        });
    }
    Ok(write_up(budget, seed, scene_name, &p, &methods))
}

fn write_up(budget: Budget, seed: u64, scene: &str, p: &Protocol, methods: &[Curves]) -> Report {
    let finals: Vec<(f64, f64)> = methods
        .iter()
        .map(|m| {
            let (mean, std) = mean_std(&m.runs);
            (
                mean.last().copied().unwrap_or(f64::NAN),
                std.last().copied().unwrap_or(f64::NAN),
            )
        })
        .collect();
    // "The same performance as MDGPS": the better of MDGPS-LQR-FLM / -PILQR at the end.
    let target = finals[0].0.min(finals[1].0) * 1.1;
    let mut table = format!(
        "| method | training episodes | final distance on test conditions (m), mean ± std | episodes to ≤ 0.05 m | episodes to ≤ {target:.3} m (1.1 × best MDGPS) |\n|---|---:|---|---:|---:|\n"
    );
    let mut series = Vec::new();
    let mut results = Vec::new();
    for (m, (last, last_std)) in methods.iter().zip(&finals) {
        let (mean, std) = mean_std(&m.runs);
        let show = |e: Option<f64>| e.map_or("not reached".to_string(), |e| format!("{e:.0}"));
        let fixed = episodes_to_reach(&m.x, &mean, 0.05);
        let relative = episodes_to_reach(&m.x, &mean, target);
        table.push_str(&format!(
            "| {} | {:.0} | {last:.4} ± {last_std:.4} | {} | {} |\n",
            m.name,
            m.x.last().copied().unwrap_or(0.0),
            show(fixed),
            show(relative),
        ));
        results.push(json!({
            "method": m.name, "episodes": m.x, "final_distance_per_evaluation": m.runs,
            "final": last, "final_std": last_std,
            "episodes_to_0.05m": fixed, "episodes_to_mdgps": relative,
        }));
        series.push(Series {
            name: m.name.clone(),
            x: m.x.clone(),
            mean,
            std: Some(std),
        });
    }
    let plot = LinePlot {
        title: "Reacher: MDGPS (LQR-FLM / PILQR / PI2) vs PPO / TRPO".into(),
        x_label: "# training episodes (log)".into(),
        y_label: "final distance on test conditions (m)".into(),
        series,
        log_x: true,
    };
    let b = format!("{budget:?}").to_lowercase();
    let flag = if scene == "reacher_v1" {
        ""
    } else {
        " --scene ref"
    };
    let markdown = format!(
        "# Fig. 3.3 (right) — reacher: MDGPS with LQR-FLM / PILQR / PI2 vs PPO / TRPO\n\n\
         Command: `closedloop experiment fig3.3-reacher --budget {b}{flag}` (seed {seed}), \
         scene `{scene}`.\n\n\
         Protocol ({b} budget): MDGPS trains one TVLG controller on each of {c} fixed random \
         conditions with {s} rollouts per condition per iteration for {i} iterations (initial \
         controller variance {INIT_VARIANCE} per action), and a 2×32 ReLU MLP global policy \
         fitted to the controllers on their samples (no extra samples); PPO and \
         TRPO (closedloop-rl defaults, 2×64 tanh Gaussian MLPs) train on randomised episodes, \
         {a} agents × {st} steps per iteration for up to {mf} iterations; {seeds} seed(s). \
         After each evaluation point the policy's mean is run without noise from {t} random \
         test conditions and the final fingertip–target distance is averaged.\n\n{table}\n\
         ![reacher](reacher_final_distance.png)\n",
        c = p.conditions,
        s = p.samples,
        i = p.iterations,
        a = p.agents,
        st = p.steps,
        mf = p.model_free_iterations,
        seeds = p.seeds,
        t = p.tests,
    );
    Report {
        markdown,
        json: json!({"experiment": "fig3.3-reacher", "scene": scene, "budget": budget, "seed": seed, "results": results}),
        plots: vec![("reacher_final_distance.png".into(), plot.into())],
    }
}
