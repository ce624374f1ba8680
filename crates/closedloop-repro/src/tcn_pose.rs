//! Table 5.4 (thesis Sec. 5.4.3): pose imitation by self-regression through the TCN. The
//! robot and the demonstrator's hand move at random (no cup contact) in front of a fixed
//! and a moving camera; a joints decoder on the TCN embedding is trained with each row's
//! supervision (Self, Human, TC+Self, TC+Human, TC+Human+Self; the labelled human set is a
//! quarter of the human sequences) and measured on held-out human sequences in held-out
//! colours: how far the robot joints it predicts are from the human's pose. The baselines
//! predict the mean training pose and uniformly random poses.

use crate::report::{Figure, Report};
use crate::workers::map_in_threads;
use crate::{Budget, ReproError};
use closedloop_core::SeedSeq;
use closedloop_nets::Backend;
use closedloop_sim::Scene;
use closedloop_sim::task::PourActor;
use closedloop_tcn::TcnError;
use closedloop_tcn::appearance::Palette;
use closedloop_tcn::dataset::SequenceSet;
use closedloop_tcn::generate::{RenderConfig, SequenceSpec, render_all};
use closedloop_tcn::motion::SequenceKind;
use closedloop_tcn::pose_imitation::{JointError, Supervision, joint_error, predict, train_pose};
use closedloop_tcn::train::TrainConfig;
use rand::RngExt;
use std::fmt::Write as _;
use std::time::Instant;

fn waves(actor: PourActor, palette: Palette, n: usize, seed: u64) -> Vec<SequenceSpec> {
    (0..n as u64)
        .map(|i| SequenceSpec {
            kind: SequenceKind::Wave,
            actor,
            palette,
            seed: SeedSeq::new(seed).child(i),
            held: false,
        })
        .collect()
}

/// Runs the reproduction.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let started = Instant::now();
    let scene = Scene::load("pour_v1")?;
    let render = RenderConfig {
        width: 96,
        height: 96,
        stride: budget.pick(4, 2, 1),
        ..RenderConfig::default()
    };
    let (n_robot, n_human, n_test) = budget.pick((2, 4, 2), (6, 8, 3), (12, 12, 6));
    let seeds = SeedSeq::new(seed ^ 0x5E1F);
    progress("rendering random motions of both embodiments");
    let mut specs = waves(PourActor::Robot, Palette::Train, n_robot, seeds.child(0));
    specs.extend(waves(
        PourActor::Human,
        Palette::Train,
        n_human,
        seeds.child(1),
    ));
    let set =
        SequenceSet::from_rendered(render_all(&scene, &specs, &render, &|_, _| {})?, &render)?;
    let test = SequenceSet::from_rendered(
        render_all(
            &scene,
            &waves(PourActor::Human, Palette::HeldOut, n_test, seeds.child(2)),
            &render,
            &|_, _| {},
        )?,
        &render,
    )?;
    let labelled: Vec<usize> = (n_robot..n_robot + (n_human / 4).max(1)).collect();
    let config = TrainConfig {
        steps: budget.pick(4, 200, 600),
        batch: budget.pick(4, 12, 12),
        seed,
        ..TrainConfig::default()
    };
    // In Supervision::ALL's order.
    let trained = map_in_threads(&Supervision::ALL, threads, progress, |&sup, _| {
        let device = Backend::Flex.device()?;
        let o = train_pose(&set, &labelled, sup, &config, Backend::Flex)?;
        let mut err = Vec::new();
        for view in 0..test.views.len() {
            err.push(joint_error(&test, &predict(&o, &test, view, &device)?)?);
        }
        Ok::<_, TcnError>((sup, err, o.curve))
    })?;
    let mut rows: Vec<(String, Vec<JointError>)> = Vec::new();
    // Baselines: the mean pose of the robot's training motions, and uniform random poses.
    let robot_poses: Vec<[f64; 4]> = set.sequences[..n_robot]
        .iter()
        .filter_map(|s| s.pose.clone())
        .flatten()
        .collect();
    let mean = [0, 1, 2, 3]
        .map(|j| robot_poses.iter().map(|p| p[j]).sum::<f64>() / robot_poses.len().max(1) as f64);
    let constant: Vec<Vec<[f64; 4]>> = test.sequences.iter().map(|s| vec![mean; s.len()]).collect();
    let mut rng = closedloop_core::seed::rng_from_seed(seed);
    let random: Vec<Vec<[f64; 4]>> = test
        .sequences
        .iter()
        .map(|s| {
            (0..s.len())
                .map(|_| {
                    [
                        rng.random_range(-0.22..0.15),
                        rng.random_range(-0.32..0.22),
                        rng.random_range(0.1..0.32),
                        rng.random_range(-1.5..1.5),
                    ]
                })
                .collect()
        })
        .collect();
    rows.push(("random poses".into(), vec![joint_error(&test, &random)?]));
    rows.push((
        "mean robot pose".into(),
        vec![joint_error(&test, &constant)?],
    ));
    for (sup, err, _) in &trained {
        rows.push((sup.label().into(), err.clone()));
    }
    let mut md = format!(
        "# Table 5.4 analogue: pose imitation by self-regression (budget {budget:?})\n\n\
         Command: `closedloop experiment table5.4-pose --budget {}` (seed {seed}, {threads} threads, {:.0} s).\n\n\
         Data: {n_robot} robot and {n_human} hand sequences of random motion ({} frames at {} fps, 96×96, views {:?}); \
         human supervision uses {} of the hand sequences; test: {n_test} hand sequences in held-out colours. \
         {} steps of {} frames (plus {} multi-view pairs for TC rows), Adam {:.0e}, linear decoder on the 32-D embedding.\n\n\
         | supervision | position error (cm) | roll error (°) | normalised error | (moving view: cm / ° / norm.) |\n|---|---|---|---|---|\n",
        format!("{budget:?}").to_lowercase(),
        started.elapsed().as_secs_f64(),
        set.sequences.first().map_or(0, |s| s.len()),
        set.fps,
        render.views,
        labelled.len(),
        config.steps,
        config.batch,
        config.batch,
        config.learning_rate
    );
    for (name, err) in &rows {
        let e = &err[0];
        let other = err.get(1).map_or("–".to_string(), |m| {
            format!(
                "{:.1} / {:.1} / {:.2}",
                m.position_cm, m.roll_deg, m.normalised
            )
        });
        let _ = writeln!(
            md,
            "| {name} | {:.1} | {:.1} | {:.2} | {other} |",
            e.position_cm, e.roll_deg, e.normalised
        );
    }
    md.push_str("\nErrors are per frame of the fixed view (first columns) and of the moving view; the normalised error divides each joint's error by its standard deviation in the test poses (a predictor that ignores the image scores about 0.8–1.0; see the mean-pose row).\n");
    let json = serde_json::json!({
        "budget": budget, "seed": seed, "train": config,
        "results": rows.iter().map(|(n, e)| serde_json::json!({"method": n, "errors": e})).collect::<Vec<_>>(),
        "curves": trained.iter().map(|(s, _, c)| serde_json::json!({"method": s.label(), "loss": c})).collect::<Vec<_>>(),
        "wall_s": started.elapsed().as_secs_f64(),
    });
    let bars = crate::bars::BarChart {
        title: "Table 5.4 analogue: pose imitation error on held-out human motion".into(),
        x_label: "normalised joint error (fixed view; mean pose ≈ 1)".into(),
        labels: rows.iter().map(|r| r.0.clone()).collect(),
        values: rows.iter().map(|r| r.1[0].normalised).collect(),
        reference: None,
    };
    md.push_str("\n![errors](table5_4.png)\n");
    let plots: Vec<(String, Figure)> = vec![("table5_4.png".into(), bars.into())];
    Ok(Report {
        markdown: md,
        json,
        plots,
    })
}
