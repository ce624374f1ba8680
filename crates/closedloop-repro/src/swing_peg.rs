//! Sec. 7.4.4 / Fig. 7.6 left / Fig. 7.7: SimOpt on `swing_peg_v1`, sim-to-sim, against a
//! "real" scene whose robot and rope differ from the source scene's nominal values.
//!
//! p_0 = N(nominal, diag(s_0²)) over the ten robot, rope, peg and box parameters of
//! [`swing_peg_robot_and_rope`]. Each SimOpt iteration trains PPO on p_i (warm-started after
//! the first), runs 3 real rollouts, and makes 3 REPS updates of p from them (Table A.4:
//! joint angles 0.05, peg position 1.0, peg motion over one step 1.0). Reported: the policy
//! of every iteration run in the real scene ([`Sizes::eval`] deterministic episodes; the
//! thesis evaluates 20), against a control that spends the same PPO iterations on p_0
//! without updates; p's mean per iteration next to the hidden truth; and the covariance,
//! in units of s_0, before and after every update (Fig. 7.7's heat maps).
//!
//! Not reproduced: the thesis' rope segment width/length and peg/box scale (not
//! expressible as overrides, see the presets), its 9600 samples per update, and its real
//! robot.

use crate::drawer_dr::success;
use crate::heatmap::HeatMaps;
use crate::plot::{LinePlot, Series};
use crate::{Budget, Figure, Report, ReproError};
use closedloop_rl::PpoConfig;
use closedloop_sim::{MujocoEnv, Override, Scene};
use closedloop_sim2real::presets::{
    swing_peg_initial_std, swing_peg_observed, swing_peg_robot_and_rope,
};
use closedloop_sim2real::{
    IterationRecord, ParamDistribution, ParamSpace, RolloutMode, SceneReality, SimOpt, SimOptConfig,
};

/// Compute per budget.
pub struct Sizes {
    /// SimOpt iterations (policies trained on p_0 … p_{n−1}).
    pub iterations: usize,
    /// PPO iterations from scratch on p_0.
    pub rl_first: usize,
    /// PPO iterations after each warm start.
    pub rl_warm: usize,
    /// REPS updates per SimOpt iteration.
    pub updates: usize,
    /// Parameter samples per update.
    pub samples: usize,
    /// PPO agents.
    pub agents: usize,
    /// Deterministic real episodes per evaluated policy.
    pub eval: usize,
}

impl Sizes {
    /// The sizes of `budget`.
    pub fn of(budget: Budget) -> Self {
        Self {
            iterations: budget.pick(2, 3, 4),
            rl_first: budget.pick(2, 120, 150),
            rl_warm: budget.pick(1, 40, 50),
            updates: budget.pick(2, 3, 3),
            samples: budget.pick(8, 100, 300),
            agents: budget.pick(4, 32, 32),
            eval: budget.pick(2, 10, 20),
        }
    }
}

/// The hidden "real" parameters, in [`swing_peg_robot_and_rope`]'s order and units: slower
/// servos (action scaling 0.5 instead of 1, as the thesis' Yumi's 0.5 → 0.25–0.44), a five
/// times stiffer and more damped rope, a peg twice as heavy, and peg and box surfaces
/// nearly twice as grippy.
pub fn truth(nominal: &[f64]) -> Vec<f64> {
    let mut t = nominal.to_vec();
    t[1] = 10.0; // arm action gain
    t[2] = -1.3; // rope bending stiffness (log10)
    t[3] = -2.3; // rope bending damping (log10)
    t[7] = 0.03; // peg mass
    t[8] = 0.9; // peg friction
    t[9] = 0.9; // box friction
    t
}

fn config(z: &Sizes, updates: usize, seed: u64) -> SimOptConfig {
    SimOptConfig {
        iterations: z.iterations,
        rl_iterations_first: z.rl_first,
        rl_iterations_warm: z.rl_warm,
        real_episodes: 3,
        updates_per_iteration: updates,
        samples_per_update: z.samples,
        observed: swing_peg_observed(),
        mode: RolloutMode::ClosedLoop,
        ppo: PpoConfig {
            agents: z.agents,
            steps_per_agent: 100,
            seed,
            ..PpoConfig::peg()
        },
        seed,
        ..SimOptConfig::default()
    }
}

/// Σ in units of s_0: Σ_ij / (s0_i s0_j).
fn scaled_cov(p: &ParamDistribution, s0: &[f64]) -> Vec<Vec<f64>> {
    let n = s0.len();
    (0..n)
        .map(|i| (0..n).map(|j| p.cov[i][j] / (s0[i] * s0[j])).collect())
        .collect()
}

/// One arm of the experiment: SimOpt (`updates` > 0) or the no-update control.
struct Arm {
    records: Vec<IterationRecord>,
    eval_success: Vec<f64>,
    wall_s: f64,
}

/// What both arms share: the source scene and space, p_0, and the real scene's hidden
/// overrides.
struct Setup {
    scene: Scene,
    space: ParamSpace,
    p0: ParamDistribution,
    hidden: Vec<Override>,
}

fn run_arm(
    z: &Sizes,
    updates: usize,
    seed: u64,
    w: &Setup,
    progress: &dyn Fn(&str),
) -> Result<Arm, ReproError> {
    let label = if updates > 0 { "SimOpt" } else { "control" };
    let mut real = SceneReality::new(w.scene.clone(), w.hidden.clone())?;
    let mut opt = SimOpt::new(
        config(z, updates, seed),
        w.scene.clone(),
        w.space.clone(),
        Vec::new(),
        w.p0.clone(),
    )?;
    let mut envs: Vec<MujocoEnv> = (0..2)
        .map(|_| MujocoEnv::new(&w.scene, &w.hidden))
        .collect::<Result<_, _>>()?;
    let started = std::time::Instant::now();
    let (mut records, mut eval_success) = (Vec::new(), Vec::new());
    for i in 0..z.iterations {
        progress(&format!("swing peg, {label}: iteration {i}"));
        let r = opt.iteration(&mut real, &mut |_| {})?;
        let policy = opt
            .policy()
            .ok_or_else(|| ReproError::Usage("no policy after an iteration".into()))?;
        let s = success(policy, &mut envs, z.eval, seed ^ 0x5EED)?.success_rate;
        progress(&format!(
            "swing peg, {label}: policy {i} succeeds in {:.0}% of {} real episodes",
            100.0 * s,
            z.eval
        ));
        eval_success.push(s);
        records.push(r);
    }
    Ok(Arm {
        records,
        eval_success,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Runs the experiment.
pub fn run(
    budget: Budget,
    seed: u64,
    _threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let z = Sizes::of(budget);
    let scene = Scene::load("swing_peg_v1")?;
    let space = ParamSpace::new(swing_peg_robot_and_rope(), &scene)?;
    let names = space.names();
    let nominal = space.nominal();
    let s0 = swing_peg_initial_std();
    let p0 = ParamDistribution::diagonal(&nominal, &s0)?;
    let xi_real = truth(&nominal);
    let setup = Setup {
        hidden: space.overrides(&xi_real)?,
        scene,
        space,
        p0,
    };
    let simopt = run_arm(&z, z.updates, seed, &setup, progress)?;
    let control = run_arm(&z, 0, seed, &setup, progress)?;
    let Setup { space, p0, .. } = setup;

    // Heat maps: p_0, then every update.
    let mut panels = vec![("p0 (initial)".to_string(), scaled_cov(&p0, &s0))];
    for r in &simopt.records {
        for (k, u) in r.updates.iter().enumerate() {
            panels.push((
                format!("iteration {}, update {}", r.iteration, k + 1),
                scaled_cov(&u.distribution, &s0),
            ));
        }
    }
    let heat = HeatMaps {
        title: "swing_peg_v1: covariance of p per SimOpt update, Σ_ij / (s0_i s0_j)".into(),
        panels: panels.clone(),
        labels: names.clone(),
        columns: 1 + z.updates,
        shared_scale: false,
    };
    let its: Vec<f64> = (0..z.iterations).map(|i| i as f64).collect();
    let curve = |name: &str, v: &[f64]| Series {
        name: name.into(),
        x: its.clone(),
        mean: v.to_vec(),
        std: None,
    };
    let real3 = |a: &Arm| -> Vec<f64> {
        a.records
            .iter()
            .map(|r| r.real_success.unwrap_or(f64::NAN))
            .collect()
    };
    let success_plot = LinePlot {
        title: "swing_peg_v1: policy trained on p_i, run in the real scene".into(),
        x_label: "SimOpt iteration i".into(),
        y_label: format!("real success rate ({} episodes)", z.eval),
        series: vec![
            curve(
                "SimOpt (3 REPS updates per iteration)",
                &simopt.eval_success,
            ),
            curve("control: same PPO budget on p_0", &control.eval_success),
        ],
        log_x: false,
    };
    // Means per iteration against the truth.
    let mut mean_table = format!(
        "| parameter | unit | nominal (p_0 mean) | s_0 | real | {} | final std |\n|---|---|---|---|---|{}---|\n",
        (1..=z.iterations)
            .map(|i| format!("mean after iteration {}", i - 1))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(z.iterations)
    );
    let last_dist = |r: &IterationRecord| {
        r.updates
            .last()
            .map_or_else(|| r.trained_on.clone(), |u| u.distribution.clone())
    };
    let final_std = simopt
        .records
        .last()
        .map_or_else(|| p0.std(), |r| last_dist(r).std());
    for (k, s) in space.specs.iter().enumerate() {
        let means: Vec<String> = simopt
            .records
            .iter()
            .map(|r| format!("{:.4}", last_dist(r).mean[k]))
            .collect();
        mean_table.push_str(&format!(
            "| {} | {} | {:.4} | {} | {:.4} | {} | {:.2e} |\n",
            s.name,
            s.unit,
            nominal[k],
            s0[k],
            xi_real[k],
            means.join(" | "),
            final_std[k]
        ));
    }
    let pct = |v: &[f64]| {
        v.iter()
            .map(|s| format!("{:.0}%", 100.0 * s))
            .collect::<Vec<_>>()
            .join(" → ")
    };
    let returns: String = simopt
        .records
        .iter()
        .zip(&control.records)
        .map(|(a, c)| {
            format!(
                "| {} | {:.1} | {:.1} | {:.1} | {:.1} |\n",
                a.iteration,
                a.sim_return,
                a.real_return.unwrap_or(f64::NAN),
                c.sim_return,
                c.real_return.unwrap_or(f64::NAN)
            )
        })
        .collect();
    let markdown = format!(
        "# SimOpt on swing-peg-in-hole (thesis Sec. 7.4.4, Fig. 7.6 left, Fig. 7.7)\n\n\
         Budget `{b}`: {it} SimOpt iterations; PPO {rf} iterations first, {rw} warm-started, \
         {ag} agents × 100 steps (Table A.4's epochs, step size and KL target); 3 real rollouts and \
         {up} REPS updates × {sa} parameter samples per iteration; every policy evaluated on {ev} \
         deterministic episodes in the real scene. Sim-to-sim: the real scene is `swing_peg_v1` \
         with the hidden parameters in the table's `real` column.\n\n\
         | | real success per iteration | wall time |\n|---|---|---|\n\
         | SimOpt | {s1} | {w1:.0} s |\n| control (no updates) | {s2} | {w2:.0} s |\n\
         | SimOpt, the 3 rollouts the update used | {s3} | |\n\n\
         ![real success](real_success.png)\n\n\
         Returns per iteration — the last PPO iteration's mean in simulation, and the 3 real \
         rollouts' mean — show whether training fits the simulation at the cost of reality:\n\n\
         | iteration | SimOpt: sim return | SimOpt: real return | control: sim return | control: real return |\n\
         |---|---|---|---|---|\n{returns}\n\
         ## The distribution\n\n{mean_table}\n\
         ![covariance heat maps](covariance.png)\n",
        b = budget.pick("tiny", "small", "full"),
        it = z.iterations,
        rf = z.rl_first,
        rw = z.rl_warm,
        ag = z.agents,
        up = z.updates,
        sa = z.samples,
        ev = z.eval,
        s1 = pct(&simopt.eval_success),
        s2 = pct(&control.eval_success),
        s3 = pct(&real3(&simopt)),
        w1 = simopt.wall_s,
        w2 = control.wall_s,
    );
    let arm_json = |method: &str, a: &Arm| {
        serde_json::json!({
            "method": method,
            "eval_success": a.eval_success,
            "real_rollout_success": real3(a),
            "iterations": a.records,
            "wall_s": a.wall_s,
        })
    };
    let plots: Vec<(String, Figure)> = vec![
        ("real_success.png".into(), success_plot.into()),
        ("covariance.png".into(), heat.into()),
    ];
    Ok(Report {
        markdown,
        json: serde_json::json!({
            "experiment": "fig7.7-swing-peg",
            "budget": budget.pick("tiny", "small", "full"),
            "parameters": names,
            "initial_std": s0,
            "real_parameters": xi_real,
            "results": [arm_json("SimOpt", &simopt), arm_json("control", &control)],
            "covariance_scaled": panels,
        }),
        plots,
    })
}
