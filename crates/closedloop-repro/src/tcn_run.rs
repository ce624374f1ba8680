//! In-process TCN runs shared by `closedloop train tcn`, `closedloop eval tcn` and the
//! Table 5.1–5.3 reproduction: one training run written as a run folder
//! (`best_loss/` and `best_classification/` checkpoints, `curve.json`, `training.png`),
//! and the figures of one evaluation (PCA scatter by view and by embodiment, a
//! nearest-neighbour strip).

use crate::ReproError;
use crate::frames::{Frame, FrameGrid};
use crate::plot::{LinePlot, Series};
use crate::scatter::Scatter;
use closedloop_data::atomic::write_file;
use closedloop_nets::{Backend, NamedTensors, Tcn, TcnConfig, load_named};
use closedloop_sim::task::PourActor;
use closedloop_tcn::TcnError;
use closedloop_tcn::dataset::SequenceSet;
use closedloop_tcn::evaluate::pca2;
use closedloop_tcn::model::{SetEmbeddings, save_tcn};
use closedloop_tcn::train::{EvalPoint, TrainConfig, TrainOutcome, train_from};
use closedloop_tcn::train_resume::TrainSnapshot;
use serde::Serialize;
use std::path::Path;

/// Rebuilds the net a selection (`best_loss` or `best_classification`) picked, `(step,
/// tensors)`, on the CPU and writes it as the TCN checkpoint `dir` (config: the net and the training
/// settings; metrics: the step and the selection); returns the net.
pub(crate) fn save_selected(
    dir: &Path,
    net_config: &TcnConfig,
    train_config: &TrainConfig,
    selection: &str,
    (step, tensors): &(usize, NamedTensors),
) -> Result<Tcn, ReproError> {
    let device = Backend::Flex.device().map_err(TcnError::from)?;
    let net = load_named(net_config.init(&device).map_err(TcnError::from)?, tensors)
        .map_err(TcnError::from)?;
    save_tcn(
        dir,
        &net,
        net_config,
        serde_json::to_value(train_config)?,
        &serde_json::json!({ "step": step, "selected_by": selection }),
    )?;
    Ok(net)
}

/// What a training run reports.
#[derive(Debug, Clone, Serialize)]
pub struct TrainSummary {
    /// The objective.
    pub method: String,
    /// Learning curve.
    pub curve: Vec<EvalPoint>,
    /// Step selected by validation loss.
    pub best_loss_step: usize,
    /// Step selected by validation classification.
    pub best_classification_step: usize,
    /// Training images per second.
    pub images_per_s: f64,
    /// Wall time (s).
    pub wall_s: f64,
}

/// Trains and writes the run folder `dir`; returns the summary and the outcome.
pub fn train_run(
    train_set: &SequenceSet,
    val_set: &SequenceSet,
    config: &TrainConfig,
    backend: Backend,
    dir: &Path,
    progress: &mut dyn FnMut(usize, usize, &EvalPoint),
) -> Result<(TrainSummary, TrainOutcome), ReproError> {
    train_run_from(
        train_set,
        val_set,
        config,
        backend,
        dir,
        None,
        progress,
        &mut |_| Ok(()),
    )
}

/// As [`train_run`], continuing from `resume` and handing `save` a snapshot after every
/// validation (see closedloop-tcn's `train_from`).
#[allow(clippy::too_many_arguments)]
pub fn train_run_from(
    train_set: &SequenceSet,
    val_set: &SequenceSet,
    config: &TrainConfig,
    backend: Backend,
    dir: &Path,
    resume: Option<&TrainSnapshot>,
    progress: &mut dyn FnMut(usize, usize, &EvalPoint),
    save: &mut dyn FnMut(TrainSnapshot) -> Result<(), TcnError>,
) -> Result<(TrainSummary, TrainOutcome), ReproError> {
    let out = train_from(train_set, val_set, config, backend, resume, progress, save)?;
    for (name, selected) in [
        ("best_loss", &out.best_loss),
        ("best_classification", &out.best_classification),
    ] {
        save_selected(&dir.join(name), &out.net_config, config, name, selected)?;
    }
    let summary = TrainSummary {
        method: config.method.label().into(),
        curve: out.curve.clone(),
        best_loss_step: out.best_loss.0,
        best_classification_step: out.best_classification.0,
        images_per_s: out.images_per_s,
        wall_s: out.wall_s,
    };
    write_file(
        &dir.join("curve.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    learning_curve(&[&summary]).render(&dir.join("training.png"))?;
    Ok((summary, out))
}

/// Validation loss and classification error over steps, one pair of curves per run.
pub fn learning_curve(runs: &[&TrainSummary]) -> LinePlot {
    let mut series = Vec::new();
    for r in runs {
        let x: Vec<f64> = r.curve.iter().map(|p| p.step as f64).collect();
        if let Some(c) = r
            .curve
            .iter()
            .map(|p| p.val_classification.map(|c| 100.0 * c))
            .collect::<Option<Vec<f64>>>()
        {
            series.push(Series {
                name: format!("{} val. classification error (%)", r.method),
                x: x.clone(),
                mean: c,
                std: None,
            });
        }
    }
    LinePlot {
        title: "TCN training: validation classification error".into(),
        x_label: "step".into(),
        y_label: "balanced 1-NN error (%)".into(),
        series,
        log_x: false,
    }
}

/// PCA scatters of an embedding, coloured by view and by embodiment.
pub fn projections(set: &SequenceSet, emb: &SetEmbeddings, what: &str) -> [Scatter; 2] {
    let pts = pca2(emb);
    let by_view = set
        .views
        .iter()
        .enumerate()
        .map(|(v, name)| {
            (
                format!("view {name}"),
                pts.iter().filter(|p| p.view == v).map(|p| p.xy).collect(),
            )
        })
        .collect();
    let actor = |s: usize| set.sequences[s].spec.map(|s| s.actor);
    let by_actor = [(PourActor::Human, "human"), (PourActor::Robot, "robot")]
        .into_iter()
        .map(|(a, name)| {
            (
                name.to_string(),
                pts.iter()
                    .filter(|p| actor(p.seq) == Some(a))
                    .map(|p| p.xy)
                    .collect(),
            )
        })
        .collect();
    [
        Scatter {
            title: format!("{what}: embeddings by view (PCA)"),
            groups: by_view,
            axes: ["PC 1".into(), "PC 2".into()],
        },
        Scatter {
            title: format!("{what}: embeddings by embodiment (PCA)"),
            groups: by_actor,
            axes: ["PC 1".into(), "PC 2".into()],
        },
    ]
}

/// A two-row strip: every `step`-th frame of sequence `query` (view `qv`), and under each
/// its nearest neighbour in sequence `target` (view `tv`).
pub fn neighbour_strip(
    set: &SequenceSet,
    emb: &SetEmbeddings,
    (query, qv): (usize, usize),
    (target, tv): (usize, usize),
    step: usize,
) -> FrameGrid {
    let frame = |s: usize, v: usize, t: usize| Frame {
        width: set.width,
        height: set.height,
        rgb: set.sequences[s].views[v][t].clone(),
    };
    let times: Vec<usize> = (0..set.sequences[query].len())
        .step_by(step.max(1))
        .collect();
    let mut frames: Vec<Frame> = times.iter().map(|&t| frame(query, qv, t)).collect();
    for &t in &times {
        let q = &emb[query][qv][t];
        let (j, _) = emb[target][tv]
            .iter()
            .enumerate()
            .map(|(j, e)| {
                (
                    j,
                    e.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum::<f32>(),
                )
            })
            .fold(
                (0, f32::INFINITY),
                |b, (j, d)| if d < b.1 { (j, d) } else { b },
            );
        frames.push(frame(target, tv, j));
    }
    FrameGrid {
        columns: times.len(),
        frames,
        scale: 1,
    }
}
