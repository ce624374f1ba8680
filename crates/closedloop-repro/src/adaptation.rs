//! Fig. 2.4 (thesis Sec. 2.5.2): single-instance adaptation without vision. A local TVLG
//! controller starts from a demonstration (the scripted full-state demonstrator's, replayed
//! with joint PD feedback) and must adapt to a displaced object: the door moved 5 cm away
//! from the robot (PI2 vs LQR-FLM), the bottle moved 5 cm and turned by 30° (PI2 only; the
//! thesis did not run LQR there either). Each iteration samples 10 rollouts; the measure is
//! the fraction of them that succeed. Thesis: PI2 opens the door in 50 % of the samples
//! after two updates and consistently after three, LQR does not; PI2 places the bottle in
//! 100 % after 8 iterations.
//!
//! Repeats use different demonstrated instances (seeds); the displacement is the same.

use crate::plot::{LinePlot, Series, mean_std};
use crate::report::Report;
use crate::run::{make_envs, task_cost};
use crate::{Budget, ReproError};
use closedloop_core::Env;
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::pi2::Pi2Config;
use closedloop_traj::samples::sample;
use closedloop_traj::{Algo, Condition, Scheme, TrainConfig, Trainer};
use closedloop_visuomotor::demos;
use serde_json::json;

/// One adaptation problem.
struct Case {
    label: &'static str,
    scene: &'static str,
    body: &'static str,
    offset: [f64; 3],
    yaw_rad: f64,
    algo: Algo,
}

const CASES: [Case; 3] = [
    Case {
        label: "door opening, PI2",
        scene: "arm7_door_v1",
        body: "door_frame",
        offset: [0.05, 0.0, 0.0],
        yaw_rad: 0.0,
        algo: Algo::Pi2,
    },
    Case {
        label: "door opening, LQR-FLM",
        scene: "arm7_door_v1",
        body: "door_frame",
        offset: [0.05, 0.0, 0.0],
        yaw_rad: 0.0,
        algo: Algo::Lqr,
    },
    Case {
        label: "pick-and-place, PI2",
        scene: "arm7_pickplace_v1",
        body: "bottle",
        offset: [0.05, 0.0, 0.0],
        yaw_rad: std::f64::consts::FRAC_PI_6,
        algo: Algo::Pi2,
    },
];

/// Candidate exploration noise levels of the arm torques, as angular accelerations (rad/s²,
/// scaled per joint by its inertia), tried smallest first; and the gripper's variance.
const ACCEL_LEVELS: [f64; 4] = [2.0, 4.0, 8.0, 16.0];
const GRIPPER_VARIANCE: f64 = 1e-4;
/// Probe rollouts per noise level.
const PROBES: usize = 10;

/// One noise-free episode of `c` from `cond`.
fn noise_free(
    envs: &mut [MujocoEnv],
    c: &closedloop_traj::Tvlg,
    cond: &Condition,
    horizon: usize,
    cost: &closedloop_core::ResolvedCost,
) -> Result<closedloop_traj::eval::Episode, ReproError> {
    let mut eps = closedloop_traj::eval::evaluate(
        &mut envs[..1],
        &[c],
        std::slice::from_ref(cond),
        horizon,
        cost,
    )?;
    Ok(eps.remove(0))
}

/// The thesis' rule for the initial noise (Sec. 2.5.2): enough that at least 10 % of the
/// rollouts make contact that counts — here, that lower the cost by ≥ 20 % below the
/// noise-free demonstration controller's on the displaced instance (the door moved, the
/// bottle moved towards the goal). Returns the level, its probe fraction and its variances.
fn calibrate(
    envs: &mut [MujocoEnv],
    base: &mut MujocoEnv,
    demo: &demos::Demonstration,
    displaced: &Condition,
    cost: &closedloop_core::ResolvedCost,
    seed: u64,
) -> Result<(f64, f64, Vec<f64>), ReproError> {
    let dx = base.spec().observation.dim();
    let horizon = base.spec().max_episode_steps;
    let mut last = None;
    for (k, &level) in ACCEL_LEVELS.iter().enumerate() {
        let v = demos::exploration_variance(base, demo.seed, level, GRIPPER_VARIANCE)?;
        let c = demos::tvlg(demo, base, dx, &v)?;
        let clean = noise_free(envs, &c, displaced, horizon, cost)?.cost;
        let s = sample(
            envs,
            &c,
            displaced,
            PROBES,
            horizon,
            cost,
            seed ^ (k as u64 + 1) << 32,
        )?;
        let better = s
            .totals()
            .iter()
            .filter(|&&t| t < clean - 0.2 * clean.abs())
            .count();
        let frac = better as f64 / PROBES as f64;
        last = Some((level, frac, v));
        if frac >= 0.1 {
            break;
        }
    }
    Ok(last.expect("at least one level"))
}

/// Adapts the demonstration of one instance to its displaced version.
fn adapt(
    case: &Case,
    iterations: usize,
    samples: usize,
    seed: u64,
    threads: usize,
) -> Result<Adapted, ReproError> {
    let scene = Scene::load(case.scene)?;
    let (list, _) = demos::record(&scene, 1, 20, seed)?;
    let demo = &list[0];
    let mut envs = make_envs(&scene, threads)?;
    let cost = task_cost(&envs[0])?;
    let mut base = MujocoEnv::new(&scene, &[])?;
    base.reset(demo.seed)
        .map_err(closedloop_traj::TrajError::from)?;
    base.displace_body(case.body, case.offset, case.yaw_rad)?;
    let displaced = Condition {
        seed: demo.seed,
        state: Some(base.get_state()),
    };
    let spec = base.spec().clone();
    let (level, touched, variance) =
        calibrate(&mut envs, &mut base, demo, &displaced, &cost, seed)?;
    let dx = spec.observation.dim();
    let controller = demos::tvlg(demo, &mut base, dx, &variance)?;
    // Does the demonstration still work on the displaced instance (noise-free)?
    let horizon = spec.max_episode_steps;
    let before = noise_free(&mut envs, &controller, &displaced, horizon, &cost)?.success;
    let config = TrainConfig {
        algo: case.algo,
        scheme: Scheme::Local,
        samples,
        init_variance: variance.iter().sum::<f64>() / variance.len() as f64,
        init_variance_per_action: Some(variance),
        pi2: Pi2Config::default(),
        seed,
        ..TrainConfig::default()
    };
    let mut tr = Trainer::new(
        config,
        vec![displaced.clone()],
        spec.max_episode_steps,
        dx,
        &vec![0.0; spec.action.dim()],
    )?;
    tr.locals[0].controller = controller;
    let mut rates = Vec::with_capacity(iterations);
    for _ in 0..iterations {
        let s = tr.iterate(&mut envs, &cost, None)?;
        rates.push(100.0 * s.success_rate[0]);
    }
    let after = noise_free(
        &mut envs,
        &tr.locals[0].controller,
        &displaced,
        horizon,
        &cost,
    )?
    .success;
    Ok(Adapted {
        rates,
        before,
        after,
        level,
        touched,
    })
}

/// What one adaptation run gave.
struct Adapted {
    /// Successful samples per iteration (%).
    rates: Vec<f64>,
    /// Whether the demonstration's controller solved the displaced instance (noise-free).
    before: bool,
    /// Whether the adapted controller does (noise-free).
    after: bool,
    /// Chosen noise level (rad/s²).
    level: f64,
    /// Share of its probe rollouts that improved on the noise-free demonstration.
    touched: f64,
}

/// Runs the experiment.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let iterations = budget.pick(2, 10, 10);
    let samples = budget.pick(3, 10, 10);
    let repeats = budget.pick(1, 1, 3);
    let mut series = Vec::new();
    let mut rows = Vec::new();
    let mut results = Vec::new();
    for case in &CASES {
        let mut runs = Vec::new();
        let (mut before, mut after, mut noise) = (0, 0, Vec::new());
        for r in 0..repeats {
            progress(&format!("{}: repeat {}/{repeats}", case.label, r + 1));
            let a = adapt(case, iterations, samples, seed + r as u64, threads)?;
            before += usize::from(a.before);
            after += usize::from(a.after);
            noise.push(json!({"accel_std": a.level, "probe_improving_fraction": a.touched}));
            runs.push(a.rates);
        }
        let levels: Vec<String> = noise
            .iter()
            .map(|n| {
                format!(
                    "{} ({:.0} %)",
                    n["accel_std"],
                    100.0 * n["probe_improving_fraction"].as_f64().unwrap_or(0.0)
                )
            })
            .collect();
        let (mean, std) = mean_std(&runs);
        rows.push(format!(
            "| {} | {} | {} | {:.0} % | {:.0} % | {:.0} % | {after}/{repeats} |",
            case.label,
            levels.join(", "),
            format_args!("{before}/{repeats}"),
            mean.first().copied().unwrap_or(f64::NAN),
            mean.get(2).copied().unwrap_or(f64::NAN),
            mean.last().copied().unwrap_or(f64::NAN),
        ));
        results.push(json!({
            "case": case.label, "scene": case.scene, "algo": format!("{:?}", case.algo),
            "displacement_m": case.offset, "rotation_rad": case.yaw_rad,
            "success_rate_percent": runs, "mean": mean, "std": std,
            "demo_controller_succeeds_before": before, "noise_free_after": after,
            "noise": noise,
        }));
        series.push(Series {
            name: case.label.into(),
            x: (0..mean.len()).map(|i| i as f64).collect(),
            mean,
            std: Some(std),
        });
    }
    let markdown = format!(
        "# Fig. 2.4: task adaptation of a demonstrated trajectory\n\n\
         Budget `{budget:?}`: {iterations} iterations × {samples} rollouts, {repeats} repeat(s) \
         (each repeat demonstrates on another instance). The door is moved 5 cm away from the \
         robot; the bottle 5 cm and 30°. The local controller starts from the scripted \
         full-state demonstration replayed with joint PD feedback. Exploration noise on the arm \
         torques is an angular acceleration times each joint's inertia, set per instance as the \
         thesis did: the smallest of {ACCEL_LEVELS:?} rad/s² at which ≥ 10 % of {PROBES} probe \
         rollouts improve the cost by ≥ 20 % over the noise-free demonstration controller \
         (the column gives the level and that fraction).\n\n\
         ![success](adaptation.png)\n\n\
         | case | noise (rad/s²) | demo controller works on the displaced instance | samples succeeding, iteration 0 | iteration 2 | last | noise-free after training |\n\
         |---|---|---|---|---|---|---|\n{}\n",
        rows.join("\n")
    );
    Ok(Report {
        markdown,
        json: json!({ "budget": budget, "iterations": iterations, "samples": samples, "repeats": repeats, "cases": results }),
        plots: vec![(
            "adaptation.png".into(),
            LinePlot {
                title: "Fig. 2.4 analogue: adaptation to a displaced object".into(),
                x_label: "iteration".into(),
                y_label: "successful samples (%)".into(),
                series,
                log_x: false,
            }
            .into(),
        )],
    })
}
