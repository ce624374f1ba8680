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

/// Exploration noise of the arm torques as an angular acceleration (rad/s², scaled per
/// joint by its inertia) and the variance of the gripper command: large enough that some
/// rollouts reach the displaced handle / bottle (the thesis asked for ≥ 10 % touching).
const ACCEL_STD: f64 = 4.0;
const GRIPPER_VARIANCE: f64 = 1e-4;

/// Success rate of the sampled rollouts per iteration, with the noise-free success of the
/// demonstration's controller on the displaced instance before training.
fn adapt(
    case: &Case,
    iterations: usize,
    samples: usize,
    seed: u64,
    threads: usize,
) -> Result<(Vec<f64>, bool, bool), ReproError> {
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
    let variance = demos::exploration_variance(&mut base, demo.seed, ACCEL_STD, GRIPPER_VARIANCE)?;
    let dx = spec.observation.dim();
    let controller = demos::tvlg(demo, &mut base, dx, &variance)?;
    // Does the demonstration still work on the displaced instance (noise-free)?
    let still_works =
        |env: &mut MujocoEnv, c: &closedloop_traj::Tvlg| -> Result<bool, ReproError> {
            let mut x = displaced.reset(env)?;
            for t in 0..c.horizon() {
                x = env
                    .step(c.mean_action(t, &x).as_slice())
                    .map_err(closedloop_traj::TrajError::from)?
                    .obs;
            }
            Ok(env.task().success(env.data()))
        };
    let before = still_works(&mut base, &controller)?;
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
    let after = still_works(&mut base, &tr.locals[0].controller)?;
    Ok((rates, before, after))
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
        let (mut before, mut after) = (0, 0);
        for r in 0..repeats {
            progress(&format!("{}: repeat {}/{repeats}", case.label, r + 1));
            let (rates, b, a) = adapt(case, iterations, samples, seed + r as u64, threads)?;
            before += usize::from(b);
            after += usize::from(a);
            runs.push(rates);
        }
        let (mean, std) = mean_std(&runs);
        rows.push(format!(
            "| {} | {} | {:.0} % | {:.0} % | {:.0} % | {after}/{repeats} |",
            case.label,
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
         full-state demonstration replayed with joint PD feedback; exploration noise on the arm \
         torques of {ACCEL_STD} rad/s² times each joint's inertia.\n\n\
         ![success](adaptation.png)\n\n\
         | case | demo controller works on the displaced instance | samples succeeding, iteration 0 | iteration 2 | last | noise-free after training |\n\
         |---|---|---|---|---|---|\n{}\n",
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
