//! Tables 5.1–5.3 (thesis Sec. 5.4.1): multi-view TCN (triplet, npairs, lifted) against the
//! single-view TCN, shuffle & learn, an untrained TCN, raw pixels and random frames, on
//! multi-view pouring sequences rendered from MuJoCo (both embodiments, held-out
//! appearances in validation and test). Each trained model is selected twice on the
//! validation split — by its lowest validation loss (Table 5.1) and by its lowest
//! validation classification error (Table 5.2) — and both are measured on the test split:
//! alignment error and balanced 1-NN attribute classification error, with Table 5.3's
//! per-attribute breakdown. The thesis' ImageNet-Inception baseline needs weights this
//! machine cannot download; the untrained trunk stands in for it. The selected nets are
//! written as checkpoints (`<checkpoints>/<method>/best_loss|best_classification`), which
//! `eval tcn` and the TCN-reward imitation read.

use crate::Budget;
use crate::ReproError;
use crate::plot::LinePlot;
use crate::report::{Figure, Report};
use crate::tcn_run::{TrainSummary, learning_curve, neighbour_strip, projections, save_selected};
use crate::workers::map_in_threads;
use closedloop_nets::Backend;
use closedloop_sim::Scene;
use closedloop_tcn::dataset::SequenceSet;
use closedloop_tcn::evaluate::{EvalReport, evaluate};
use closedloop_tcn::generate::{RenderConfig, render_all};
use closedloop_tcn::model::{Embedder, SetEmbeddings};
use closedloop_tcn::plan::{SplitPlan, specs};
use closedloop_tcn::train::{Method, TrainConfig, TrainOutcome, train};
use std::fmt::Write as _;
use std::time::Instant;

/// One row of the tables.
struct Row {
    name: String,
    report: EvalReport,
    step: Option<usize>,
}

pub(crate) fn settings(budget: Budget, seed: u64) -> (SplitPlan, RenderConfig, TrainConfig) {
    let render = RenderConfig {
        width: 96,
        height: 96,
        stride: budget.pick(4, 2, 1),
        ..RenderConfig::default()
    };
    let train = TrainConfig {
        steps: budget.pick(4, 200, 1000),
        batch: budget.pick(4, 12, 12),
        eval_every: budget.pick(2, 50, 100),
        val_batches: budget.pick(2, 4, 8),
        seed,
        ..TrainConfig::default()
    };
    (
        budget.pick(SplitPlan::tiny(), SplitPlan::tiny(), SplitPlan::full()),
        render,
        train,
    )
}

pub(crate) fn render_split(
    scene: &Scene,
    split: &str,
    plan: &SplitPlan,
    render: &RenderConfig,
    seed: u64,
) -> Result<(SequenceSet, f64), ReproError> {
    let comp = plan
        .splits()
        .iter()
        .find(|(s, _)| *s == split)
        .map(|s| s.1)
        .unwrap_or(plan.test);
    let t0 = Instant::now();
    let seqs = render_all(scene, &specs(split, comp, seed), render, &|_, _| {})?;
    let frames: usize = seqs
        .iter()
        .map(|s| s.views.iter().map(Vec::len).sum::<usize>())
        .sum();
    let fps = frames as f64 / t0.elapsed().as_secs_f64();
    Ok((SequenceSet::from_rendered(seqs, render)?, fps))
}

/// Trains `methods`, `threads` at a time (each run is single-threaded on the CPU).
pub(crate) fn train_all(
    train_set: &SequenceSet,
    val_set: &SequenceSet,
    methods: &[Method],
    base: &TrainConfig,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Vec<(Method, TrainOutcome)>, ReproError> {
    let mut out = map_in_threads(methods, threads, progress, |&method, say| {
        let cfg = TrainConfig {
            method,
            ..base.clone()
        };
        train(train_set, val_set, &cfg, Backend::Flex, &mut |st, n, p| {
            say(&format!(
                "{}: step {st}/{n}, val loss {:.4}, val class. {:.1} %",
                method.label(),
                p.val_loss,
                100.0 * p.val_classification.unwrap_or(f64::NAN)
            ));
        })
        .map(|o| (method, o))
    })?;
    out.sort_by_key(|(m, _)| Method::ALL.iter().position(|x| x == m));
    Ok(out)
}

fn fmt(e: Option<f64>) -> String {
    e.map_or("–".into(), |v| format!("{:.1} %", 100.0 * v))
}

fn table(title: &str, rows: &[Row]) -> String {
    let mut s = format!(
        "### {title}\n\n| method | alignment error | classification error | training step |\n|---|---|---|---|\n"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            r.name,
            fmt(r.report.alignment_error),
            fmt(r.report.classification.as_ref().map(|c| c.mean)),
            r.step.map_or("–".into(), |v| v.to_string())
        );
    }
    s
}

fn attributes(rows: &[Row]) -> String {
    let mut s = String::from(
        "| method | hand contact | within pouring distance | container angle | beads flowing | recipient has beads |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        if let Some(c) = &r.report.classification {
            let cells: Vec<String> = c
                .per_attribute
                .iter()
                .map(|e| format!("{:.1} %", 100.0 * e))
                .collect();
            let _ = writeln!(s, "| {} | {} |", r.name, cells.join(" | "));
        }
    }
    s
}

/// Runs the reproduction.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    checkpoints: &std::path::Path,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let started = Instant::now();
    let (plan, render, base) = settings(budget, seed);
    let scene = Scene::load("pour_v1")?;
    progress("rendering the multi-view sequences");
    let (train_set, render_fps) = render_split(&scene, "train", &plan, &render, seed)?;
    let (val_set, _) = render_split(&scene, "val", &plan, &render, seed)?;
    let (test_set, _) = render_split(&scene, "test", &plan, &render, seed)?;
    let trained = train_all(&train_set, &val_set, &Method::ALL, &base, threads, progress)?;
    progress("evaluating on the test split");
    let device = Backend::Flex
        .device()
        .map_err(closedloop_tcn::TcnError::from)?;
    let net_config = base.net_config(96, 96);
    let mut baselines = vec![
        ("random".to_string(), Embedder::Random(32, seed)),
        ("raw pixels (16×16)".to_string(), Embedder::Pixels(16)),
    ];
    let untrained = closedloop_nets::device::try_seeded(&device, seed, || net_config.init(&device))
        .map_err(closedloop_tcn::TcnError::from)?;
    baselines.push((
        "untrained TCN".into(),
        Embedder::Net(Box::new(untrained), device.clone()),
    ));
    let mut by_loss: Vec<Row> = Vec::new();
    let mut by_class: Vec<Row> = Vec::new();
    let mut embeddings: Vec<(String, SetEmbeddings)> = Vec::new();
    for (name, e) in &baselines {
        let (report, emb) = evaluate(&test_set, e, true)?;
        by_loss.push(Row {
            name: name.clone(),
            report: report.clone(),
            step: None,
        });
        by_class.push(Row {
            name: name.clone(),
            report,
            step: None,
        });
        embeddings.push((name.clone(), emb));
    }
    let mut summaries: Vec<TrainSummary> = Vec::new();
    for (method, out) in &trained {
        let train_cfg = TrainConfig {
            method: *method,
            ..base.clone()
        };
        for (rows, selection, selected) in [
            (&mut by_loss, "best_loss", &out.best_loss),
            (
                &mut by_class,
                "best_classification",
                &out.best_classification,
            ),
        ] {
            let (step, tensors) = selected;
            let net = save_selected(
                &checkpoints.join(method.label()).join(selection),
                &train_cfg.net_config(96, 96),
                &train_cfg,
                selection,
                selected,
            )?;
            let (report, emb) = evaluate(
                &test_set,
                &Embedder::Net(Box::new(net), device.clone()),
                true,
            )?;
            if std::ptr::eq(tensors, &out.best_loss.1) {
                embeddings.push((method.label().to_string(), emb));
            }
            rows.push(Row {
                name: method.label().into(),
                report,
                step: Some(*step),
            });
        }
        summaries.push(TrainSummary {
            method: method.label().into(),
            curve: out.curve.clone(),
            best_loss_step: out.best_loss.0,
            best_classification_step: out.best_classification.0,
            images_per_s: out.images_per_s,
            wall_s: out.wall_s,
        });
    }
    let mut plots: Vec<(String, Figure)> = Vec::new();
    let curve: LinePlot = learning_curve(&summaries.iter().collect::<Vec<_>>());
    plots.push(("val_classification.png".into(), curve.into()));
    let pours: Vec<usize> = (0..test_set.sequences.len())
        .filter(|&s| test_set.sequences[s].key_frames.is_some())
        .collect();
    let human = pours.iter().copied().find(|&s| {
        test_set.sequences[s].spec.map(|p| p.actor) == Some(closedloop_sim::task::PourActor::Human)
    });
    let robot = pours.iter().copied().find(|&s| {
        test_set.sequences[s].spec.map(|p| p.actor) == Some(closedloop_sim::task::PourActor::Robot)
    });
    for (name, emb) in &embeddings {
        if !["mv-triplet", "untrained TCN", "shuffle-learn"].contains(&name.as_str()) {
            continue;
        }
        let tag = name.replace(' ', "_");
        let [v, a] = projections(&test_set, emb, name);
        plots.push((format!("pca_view_{tag}.png"), v.into()));
        plots.push((format!("pca_embodiment_{tag}.png"), a.into()));
        if let (Some(h), Some(r)) = (human, robot) {
            let step = (test_set.sequences[h].len() / 8).max(1);
            plots.push((
                format!("neighbours_{tag}.png"),
                neighbour_strip(&test_set, emb, (h, 0), (r, 1), step).into(),
            ));
        }
    }
    let order = |rows: &mut Vec<Row>| {
        rows.sort_by(|a, b| {
            let k = |r: &Row| r.report.alignment_error.unwrap_or(1.0);
            k(b).total_cmp(&k(a))
        })
    };
    order(&mut by_loss);
    order(&mut by_class);
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Tables 5.1–5.3: TCN pouring alignment and attribute classification (budget {budget:?})\n"
    );
    let _ = writeln!(
        md,
        "Command: `closedloop experiment tcn-tables --budget {}` (seed {seed}, {threads} training threads, {:.0} s).\n",
        format!("{budget:?}").to_lowercase(),
        started.elapsed().as_secs_f64()
    );
    let _ = writeln!(
        md,
        "Data: {} train / {} validation / {} test sequences of {} frames at {} fps, {}×{} px, views {:?}; \
         validation and test use held-out hue bands. Rendering ran at {:.0} frames/s.\n",
        train_set.sequences.len(),
        val_set.sequences.len(),
        test_set.sequences.len(),
        train_set.sequences.first().map_or(0, |s| s.len()),
        train_set.fps,
        render.width,
        render.height,
        render.views,
        render_fps
    );
    let _ = writeln!(
        md,
        "Training: {} steps of {} pairs/tuples, Adam {:.0e}, width multiplier {}, embedding {}; \
         validation every {} steps.\n",
        base.steps,
        base.batch,
        base.learning_rate,
        base.width_multiplier,
        base.embedding,
        base.eval_every
    );
    md.push_str(&table(
        "Table 5.1 analogue: models selected by validation loss",
        &by_loss,
    ));
    md.push('\n');
    md.push_str(&table(
        "Table 5.2 analogue: models selected by validation classification",
        &by_class,
    ));
    md.push_str("\n### Table 5.3 analogue: per-attribute classification error (selected by validation loss)\n\n");
    md.push_str(&attributes(&by_loss));
    md.push_str("\n### Training throughput\n\n| method | images/s | wall (s) |\n|---|---|---|\n");
    for s in &summaries {
        let _ = writeln!(
            md,
            "| {} | {:.1} | {:.0} |",
            s.method, s.images_per_s, s.wall_s
        );
    }
    md.push_str("\n![validation classification](val_classification.png)\n");
    for (name, _) in &plots {
        if name.starts_with("pca") || name.starts_with("neighbours") {
            let _ = writeln!(md, "\n![{name}]({name})");
        }
    }
    let json_rows = |rows: &[Row]| -> serde_json::Value {
        rows.iter()
            .map(|r| serde_json::json!({"method": r.name, "step": r.step, "report": r.report}))
            .collect()
    };
    let json = serde_json::json!({
        "budget": budget, "seed": seed, "threads": threads,
        "plan": plan, "render": render, "train": base,
        "render_frames_per_s": render_fps,
        "results": json_rows(&by_loss),
        "selected_by_loss": json_rows(&by_loss),
        "selected_by_classification": json_rows(&by_class),
        "training": summaries,
        "wall_s": started.elapsed().as_secs_f64(),
    });
    Ok(Report {
        markdown: md,
        json,
        plots,
    })
}
