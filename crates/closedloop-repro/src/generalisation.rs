//! Fig. 2.7 / Sec. 2.5.3: generalisation of visuomotor policies trained with global policy
//! sampling versus local sampling only. Both arms start from the same 5 scripted full-state
//! demonstrations and the same pose-pre-trained, frozen conv trunk; both run 2 local
//! (MDGPS-PI2) iterations on the demonstrated instances, then either global policy sampling
//! (10 rollouts × 5 fresh random instances per iteration, lower head learning rate, raised
//! noise, for pick-and-place a widening curriculum) or more local sampling. The policy sees
//! the 80×64 camera frame (as feature points) and the robot state only. Measure: success of
//! the noise-free policy on random test instances (thesis: 30), tested after iterations.
//! Thesis: door 43.3 % (local) vs 93.3 % (global); pick-and-place 40 % after
//! initialisation → 86.7 % with global sampling.
//!
//! Also measured: rendered frames per second during training, the iteration's wall time split
//! into simulation / rendering / trunk, and the same split for the thesis' 256×320 input.

use crate::frames::{Frame, FrameGrid};
use crate::plot::{LinePlot, Series};
use crate::report::Report;
use crate::vision_pretrain::{Pretrained, pretrain};
use crate::visuomotor_budget::gps_config;
use crate::{Budget, ReproError};
use closedloop_core::{Env, ResolvedCost};
use closedloop_nets::VisuomotorConfig;
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::policy::GlobalPolicy;
use closedloop_visuomotor::{
    AfterInit, FrozenTrunk, GpsVisionRun, IterationRecord, Timers, VisualEnv, placement,
};
use serde_json::json;
use std::sync::Arc;

/// Per-frame cost (ms) of rendering and of the trunk at an image size.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FrameCost {
    /// Width × height.
    pub size: (usize, usize),
    /// Rendering, ms per frame.
    pub render_ms: f64,
    /// Trunk forward pass, ms per frame (batch 1).
    pub trunk_ms: f64,
    /// Physics, ms per control step.
    pub sim_ms: f64,
}

fn frame_cost(
    scene: &Scene,
    cfg: &VisuomotorConfig,
    steps: usize,
) -> Result<FrameCost, ReproError> {
    let trunk = Arc::new(FrozenTrunk::random(cfg, 0)?);
    let timers = Arc::new(Timers::default());
    let mut env = VisualEnv::new(scene, "shoulder", trunk, timers.clone())?;
    let du = env.spec().action.dim();
    env.reset(0).map_err(closedloop_traj::TrajError::from)?;
    for _ in 0..steps {
        env.step(&vec![0.0; du])
            .map_err(closedloop_traj::TrajError::from)?;
    }
    let t = timers.snapshot();
    let n = t.frames.max(1) as f64;
    Ok(FrameCost {
        size: (cfg.width, cfg.height),
        render_ms: 1e3 * t.render_s / n,
        trunk_ms: 1e3 * t.net_s / n,
        sim_ms: 1e3 * t.sim_s / n,
    })
}

/// Frames the policy saw in one noise-free test episode (every `stride` steps).
fn policy_frames(
    run: &GpsVisionRun,
    env: &mut VisualEnv,
    stride: usize,
) -> Result<(Vec<Frame>, bool), ReproError> {
    let cond = run.test_instances().remove(0);
    let mut x = cond.reset(env)?;
    let mut out = Vec::new();
    for t in 0..run.trainer.horizon {
        if t % stride == 0 {
            let img = env.render()?;
            out.push(Frame {
                width: img.width,
                height: img.height,
                rgb: img.rgb,
            });
        }
        x = env
            .step(&run.policy.mean(&x))
            .map_err(closedloop_traj::TrajError::from)?
            .obs;
    }
    let ok = env.inner().task().success(env.inner().data());
    Ok((out, ok))
}

struct Arm {
    name: &'static str,
    run: GpsVisionRun,
}

/// Runs the experiment on `scene_name` (`arm7_door_v1` or `arm7_pickplace_v1`).
pub fn run(
    scene_name: &str,
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let scene = Scene::load(scene_name)?;
    let mut base = MujocoEnv::new(&scene, &[])?;
    let du = base.spec().action.dim();
    let state_dim = closedloop_sim::task::robot_state_names().len();
    let global_cfg = gps_config(scene_name, budget, AfterInit::Global, seed);
    progress("demonstrations");
    let (demo_list, tried) = placement::record_spread(&scene, global_cfg.demos, 64, seed)?;
    progress("pose data and pre-training");
    let (trunk, pre) = pretrain(&scene, budget, state_dim, du, seed, progress)?;
    let trunk = Arc::new(trunk);
    let timers = Arc::new(Timers::default());
    let mut envs = VisualEnv::many(&scene, &global_cfg.camera, &trunk, &timers, threads)?;
    let cost = ResolvedCost::resolve(&base.task().cost(), &envs[0].spec().observation.names)
        .map_err(|e| ReproError::Usage(format!("task cost: {e}")))?;
    let mut arms = Vec::new();
    for (name, after) in [
        ("global sampling", AfterInit::Global),
        ("local sampling only", AfterInit::Local),
    ] {
        let cfg = gps_config(scene_name, budget, after, seed);
        let mut run = GpsVisionRun::new(&scene, cfg, &trunk, &demo_list, &envs[0])?;
        while !run.done() {
            let r = run.iterate(&mut envs, &mut base, &cost, &timers)?;
            progress(&format!(
                "{name}: iteration {} ({}) mean cost {:.1}{}",
                r.iteration,
                r.phase,
                r.stats.mean_cost,
                r.test.as_ref().map_or(String::new(), |t| format!(
                    ", test success {:.0} %",
                    100.0 * t.success_rate
                ))
            ));
        }
        arms.push(Arm { name, run });
    }
    progress("timing at the thesis' 256×320 input");
    let small_cost = frame_cost(&scene, trunk.config(), 20)?;
    let thesis_cfg = VisuomotorConfig::thesis()
        .with_state_dim(state_dim)
        .with_action_dim(du);
    let thesis_cost = frame_cost(&scene, &thesis_cfg, 10)?;
    let (frames, frame_ok) =
        policy_frames(&arms[0].run, &mut envs[0], arms[0].run.trainer.horizon / 6)?;
    report(
        scene_name,
        budget,
        tried,
        &pre,
        &arms,
        [&small_cost, &thesis_cost],
        frames,
        frame_ok,
        threads,
    )
}

fn test_curve(run: &GpsVisionRun) -> (Vec<f64>, Vec<f64>) {
    run.history
        .iter()
        .filter_map(|r| {
            r.test
                .as_ref()
                .map(|t| (r.iteration as f64 + 1.0, 100.0 * t.success_rate))
        })
        .unzip()
}

fn final_demonstrated(run: &GpsVisionRun) -> f64 {
    run.history
        .iter()
        .rev()
        .find_map(|r| r.demonstrated.as_ref())
        .map_or(f64::NAN, |t| 100.0 * t.success_rate)
}

fn final_success(run: &GpsVisionRun) -> f64 {
    run.history
        .iter()
        .rev()
        .find_map(|r| r.test.as_ref())
        .map_or(f64::NAN, |t| 100.0 * t.success_rate)
}

fn after_init_success(run: &GpsVisionRun) -> f64 {
    run.history
        .get(run.config.init_iterations.saturating_sub(1))
        .and_then(|r| r.test.as_ref())
        .map_or(f64::NAN, |t| 100.0 * t.success_rate)
}

#[allow(clippy::too_many_arguments)]
fn report(
    scene: &str,
    budget: Budget,
    tried: usize,
    pre: &Pretrained,
    arms: &[Arm],
    costs: [&FrameCost; 2],
    frames: Vec<Frame>,
    frame_ok: bool,
    threads: usize,
) -> Result<Report, ReproError> {
    let g = &arms[0].run;
    let global_iters: Vec<&IterationRecord> =
        g.history.iter().filter(|r| r.phase == "global").collect();
    let per_iter = |f: &dyn Fn(&IterationRecord) -> f64| {
        let v: Vec<f64> = global_iters.iter().map(|r| f(r)).collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let (wall, n_frames) = (
        per_iter(&|r| r.wall_s),
        per_iter(&|r| r.timing.frames as f64),
    );
    let (sim, rend, net) = (
        per_iter(&|r| r.timing.sim_s),
        per_iter(&|r| r.timing.render_s),
        per_iter(&|r| r.timing.net_s),
    );
    let thesis_iter_s = n_frames * (costs[1].render_ms + costs[1].trunk_ms + costs[1].sim_ms)
        / 1e3
        / threads as f64;
    let thesis_line = match scene {
        "arm7_pickplace_v1" => "40 % after initialisation → 86.7 % after 20 global iterations",
        _ => "43.3 % (local sampling only) vs 93.3 % (global policy sampling)",
    };
    let rows: Vec<String> = arms
        .iter()
        .map(|a| {
            format!(
                "| {} | {:.0} % | {:.0} % | {:.0} % | {} |",
                a.name,
                after_init_success(&a.run),
                final_success(&a.run),
                final_demonstrated(&a.run),
                a.run.config.iterations()
            )
        })
        .collect();
    let markdown = format!(
        "# Fig. 2.7 analogue: generalisation on `{scene}`\n\n\
         Budget `{budget:?}`. {demos} scripted full-state demonstrations ({tried} instances tried). \
         Pose pre-training on {rnd} random-pose + {prac} practice frames of {w}×{h} \
         ({tr} train / {te} held-out): held-out error per point {u:.1} cm untrained → {p:.1} cm \
         after {ep} epochs. Test: {tests} random instances, noise-free policy.\n\n\
         | training | test success after initialisation | final test success | final success on the demonstrated instances | iterations |\n|---|---|---|---|---|\n{rows}\n\n\
         Thesis: {thesis_line}.\n\n![success](success.png)\n\n![pose](pose_training.png)\n\n\
         What the policy saw in a test episode ({outcome}): ![frames](policy_frames.png)\n\n\
         Pose-data examples: ![pose data](pose_frames.png)\n\n\
         ## Performance ({threads} threads)\n\n\
         Global-sampling iteration: {wall:.1} s wall, {nf:.0} frames rendered ({fps:.0} frames/s over the \
         whole iteration); thread-seconds: simulation {sim:.1}, rendering {rend:.1}, trunk {net:.1} \
         (the rest is PI2, linearisation and the head fit).\n\n\
         | input | render ms/frame | trunk ms/frame | physics ms/step |\n|---|---|---|---|\n\
         | {w}×{h} (this run) | {r0:.2} | {n0:.2} | {s0:.3} |\n| 320×256 (thesis) | {r1:.2} | {n1:.2} | {s1:.3} |\n\n\
         At the thesis' input size an iteration's rollouts would take ≈ {thesis_iter_s:.0} s on these {threads} threads.\n",
        demos = g.demo_seeds.len(),
        rnd = pre.frames.0,
        prac = pre.frames.1,
        w = costs[0].size.0,
        h = costs[0].size.1,
        tr = pre.split.0,
        te = pre.split.1,
        u = pre.untrained_cm,
        p = pre.heldout_cm.last().copied().unwrap_or(f64::NAN),
        ep = pre.heldout_cm.len(),
        tests = g.config.test_instances,
        rows = rows.join("\n"),
        outcome = if frame_ok { "success" } else { "failure" },
        nf = n_frames,
        fps = n_frames / wall.max(1e-9),
        r0 = costs[0].render_ms,
        n0 = costs[0].trunk_ms,
        s0 = costs[0].sim_ms,
        r1 = costs[1].render_ms,
        n1 = costs[1].trunk_ms,
        s1 = costs[1].sim_ms,
    );
    let series = arms
        .iter()
        .map(|a| {
            let (x, y) = test_curve(&a.run);
            Series {
                name: a.name.into(),
                x,
                mean: y,
                std: None,
            }
        })
        .collect();
    let json = json!({
        "scene": scene, "budget": budget, "demonstrations_tried": tried, "pose": pre,
        "arms": arms.iter().map(|a| json!({
            "name": a.name, "config": a.run.config, "history": a.run.history,
            "success_after_init_percent": after_init_success(&a.run),
            "final_success_percent": final_success(&a.run),
            "final_demonstrated_success_percent": final_demonstrated(&a.run),
        })).collect::<Vec<_>>(),
        "frame_cost": costs, "threads": threads,
        "global_iteration": {"wall_s": wall, "frames": n_frames, "sim_s": sim, "render_s": rend, "trunk_s": net,
                              "thesis_size_rollout_s": thesis_iter_s},
    });
    let pose_plot = LinePlot {
        title: "pose pre-training".into(),
        x_label: "epoch".into(),
        y_label: "held-out error per point (cm)".into(),
        series: vec![Series {
            name: "held-out".into(),
            x: (1..=pre.heldout_cm.len()).map(|e| e as f64).collect(),
            mean: pre.heldout_cm.clone(),
            std: None,
        }],
        log_x: false,
    };
    Ok(Report {
        markdown,
        json,
        plots: vec![
            (
                "success.png".into(),
                LinePlot {
                    title: format!("Fig. 2.7 analogue: {scene}"),
                    x_label: "iterations done".into(),
                    y_label: "test success (%)".into(),
                    series,
                    log_x: false,
                }
                .into(),
            ),
            ("pose_training.png".into(), pose_plot.into()),
            (
                "policy_frames.png".into(),
                FrameGrid {
                    columns: frames.len(),
                    frames,
                    scale: 3,
                }
                .into(),
            ),
            (
                "pose_frames.png".into(),
                FrameGrid {
                    frames: pre.examples.clone(),
                    columns: 6,
                    scale: 3,
                }
                .into(),
            ),
        ],
    })
}
