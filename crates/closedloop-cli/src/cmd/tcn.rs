//! The TCN commands (thesis ch. 5): `dataset multiview` renders the multi-view pouring
//! sequences, `train tcn` trains one objective with model selection on a validation set,
//! `eval tcn` measures a checkpoint or a baseline on a test set.
//!
//! `train tcn` logs every validation to `metrics.jsonl` and saves `state/` with it, so
//! `--resume` continues a killed run exactly ([`super::tcn_resume`]).

use crate::Global;
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use closedloop_data::RunDir;
use closedloop_data::atomic::write_file;
use closedloop_nets::Backend;
use closedloop_repro::tcn_run::{neighbour_strip, projections, train_run_from};
use closedloop_sim::Scene;
use closedloop_tcn::TcnError;
use closedloop_tcn::dataset::SequenceSet;
use closedloop_tcn::evaluate::{EvalReport, evaluate};
use closedloop_tcn::generate::RenderConfig;
use closedloop_tcn::model::{Embedder, load_tcn};
use closedloop_tcn::plan::{SplitPlan, generate};
use closedloop_tcn::train::{Method, TrainConfig};
use std::path::PathBuf;
use std::sync::Mutex;

/// Arguments of `dataset multiview`.
#[derive(Args, Debug)]
pub struct MultiviewArgs {
    /// Output folder (gets train/, val/, test/).
    #[arg(long)]
    pub out: PathBuf,
    /// How many sequences: tiny (8 + 4 + 4), full (36 + 8 + 10) or large (180 + 8 + 10:
    /// full's validation and test splits with five times its training video).
    #[arg(long, default_value = "tiny")]
    pub budget: String,
    /// Image size WIDTHxHEIGHT of every view.
    #[arg(long, value_parser = super::render::parse_size, default_value = "128x128")]
    pub size: (usize, usize),
    /// Record every n-th control step (20 fps / n).
    #[arg(long, default_value_t = 1)]
    pub stride: usize,
    /// Scene (a pour_v1-compatible MJCF).
    #[arg(long, default_value = "pour_v1")]
    pub scene: String,
    /// Replace existing datasets.
    #[arg(long)]
    pub overwrite: bool,
}

/// Runs `dataset multiview`.
pub fn multiview(g: Global, a: MultiviewArgs) -> Result<()> {
    let plan = SplitPlan::by_name(&a.budget)?;
    let scene = Scene::load(&a.scene)?;
    let config = RenderConfig {
        width: a.size.0,
        height: a.size.1,
        stride: a.stride,
        ..RenderConfig::default()
    };
    let total: usize = plan.splits().iter().map(|(_, c)| c.total()).sum();
    let pb = Mutex::new(crate::progress::bar(total as u64, "sequences", g.quiet));
    let roots = generate(
        &scene,
        &plan,
        &config,
        g.seed,
        &a.out,
        a.overwrite,
        &|s, _, _| {
            if let Ok(pb) = pb.lock() {
                pb.set_message(s.to_string());
                pb.inc(1);
            }
        },
    )?;
    if let Ok(pb) = pb.lock() {
        pb.finish_and_clear();
    }
    if !g.quiet {
        for r in roots {
            println!("wrote {}", r.display());
        }
    }
    Ok(())
}

/// `--loss` values.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum LossArg {
    /// Triplet (semi-hard mining for multi-view; explicit triplets for single-view).
    Triplet,
    /// npairs (multi-view).
    Npairs,
    /// Lifted structured (multi-view).
    Lifted,
    /// Shuffle & learn's order classification (the baseline).
    Shuffle,
}

/// Arguments of `train tcn`.
#[derive(Args, Debug)]
pub struct TcnTrainArgs {
    /// Training dataset(s) (`dataset multiview`'s train/).
    #[arg(long, required = true, num_args = 1..)]
    pub train: Vec<PathBuf>,
    /// Validation dataset (model selection).
    #[arg(long)]
    pub val: PathBuf,
    /// Loss.
    #[arg(long, value_enum, default_value = "triplet")]
    pub loss: LossArg,
    /// multi (simultaneous views are positives) or single (temporal neighbours).
    #[arg(long, default_value = "multi")]
    pub views: String,
    /// Optimiser steps.
    #[arg(long, default_value_t = 600)]
    pub steps: usize,
    /// Pairs / tuples per step.
    #[arg(long, default_value_t = 16)]
    pub batch: usize,
    /// Sequences each batch is split between (multi-view losses per sequence; batch-norm
    /// statistics across them).
    #[arg(long, default_value_t = 1)]
    pub batch_sequences: usize,
    /// Adam step size.
    #[arg(long, default_value_t = 1e-3)]
    pub lr: f64,
    /// Validate every n steps.
    #[arg(long, default_value_t = 100)]
    pub eval_every: usize,
    /// TCN width multiplier.
    #[arg(long, default_value_t = 0.25)]
    pub width_multiplier: f64,
    /// Backend: flex (CPU), ndarray, wgpu.
    #[arg(long, default_value = "flex")]
    pub backend: String,
    /// Run name (default: tcn-<method>).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
    /// Continue the run from its last validation (`state/`), with its settings and data.
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
}

/// The settings a resume must not change: the training config, the data and the backend.
fn settings(config: &TrainConfig, a: &TcnTrainArgs) -> Result<serde_json::Value> {
    let mut v = serde_json::to_value(config)?;
    if let Some(o) = v.as_object_mut() {
        o.insert("train".into(), serde_json::to_value(&a.train)?);
        o.insert("val".into(), serde_json::to_value(&a.val)?);
        o.insert("backend".into(), a.backend.clone().into());
    }
    Ok(v)
}

/// Runs `train tcn`.
pub fn train(g: Global, a: TcnTrainArgs) -> Result<()> {
    let loss = match a.loss {
        LossArg::Triplet => "triplet",
        LossArg::Npairs => "npairs",
        LossArg::Lifted => "lifted",
        LossArg::Shuffle => "shuffle",
    };
    let method = Method::parse(&a.views, loss)?;
    let mut config = TrainConfig {
        method,
        steps: a.steps,
        batch: a.batch,
        batch_sequences: a.batch_sequences,
        learning_rate: a.lr,
        eval_every: a.eval_every,
        width_multiplier: a.width_multiplier,
        seed: g.seed,
        ..TrainConfig::default()
    };
    let backend = Backend::parse(&a.backend)?;
    let train_set = SequenceSet::load_all(&a.train).context("loading the training data")?;
    let val_set = SequenceSet::load(&a.val).context("loading the validation data")?;
    let name = a
        .run
        .clone()
        .unwrap_or_else(|| format!("tcn-{}", method.label()));
    let run = RunDir::new(&a.checkpoints, &name)?;
    let metrics = run.path().join("metrics.jsonl");
    let resumed = if a.resume {
        let (saved, snap) = super::tcn_resume::load(&run)?;
        // The global --seed defaults to 0: read as "not given" here.
        if g.seed == 0
            && let Some(seed) = saved.get("seed").and_then(serde_json::Value::as_u64)
        {
            config.seed = seed;
        }
        super::tcn_resume::check_same(&saved, &settings(&config, &a)?)?;
        super::history::truncate(&metrics, snap.progress.curve.len())?;
        Some(snap)
    } else {
        run.check_replaceable(a.overwrite)?;
        run.recreate()?;
        std::fs::File::create(&metrics)?;
        None
    };
    let saved_settings = settings(&config, &a)?;
    let pb = crate::progress::bar(a.steps as u64, "steps", g.quiet);
    if let Some(snap) = &resumed {
        pb.set_position(snap.progress.step as u64);
    }
    let log_line = |p: &closedloop_tcn::train::EvalPoint| -> Result<()> {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new().append(true).open(&metrics)?;
        writeln!(f, "{}", serde_json::to_string(p)?)?;
        Ok(())
    };
    let mut log_error = None;
    let (summary, _) = train_run_from(
        &train_set,
        &val_set,
        &config,
        backend,
        run.path(),
        resumed.as_ref(),
        &mut |s, total, p| {
            if let Err(e) = log_line(p) {
                log_error.get_or_insert(e);
            }
            pb.set_position(s as u64);
            pb.set_message(format!("val {:.3}", p.val_loss));
            let class = p.val_classification.map_or(String::new(), |c| {
                format!(", val classification {:.1} %", 100.0 * c)
            });
            crate::progress::log(
                &pb,
                g.quiet,
                &format!(
                    "step {s}/{total}: train loss {:.4}, val loss {:.4}{class}",
                    p.train_loss, p.val_loss
                ),
            );
        },
        &mut |snap| {
            super::tcn_resume::save(&run, &saved_settings, &snap)
                .map_err(|e| TcnError::Config(format!("saving the run state: {e:#}")))
        },
    )?;
    if let Some(e) = log_error {
        return Err(e.context(format!("writing {}", metrics.display())));
    }
    pb.finish_and_clear();
    if !g.quiet {
        println!(
            "{}: best validation loss at step {}, best validation classification at step {}; \
             {:.1} training images/s; saved {}",
            summary.method,
            summary.best_loss_step,
            summary.best_classification_step,
            summary.images_per_s,
            run.path().display()
        );
    }
    Ok(())
}

/// `--baseline` values.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum BaselineArg {
    /// A random frame (i.i.d. random embeddings).
    Random,
    /// An untrained TCN (seeded initialisation).
    Untrained,
    /// Raw pixels downsampled to 16×16.
    Pixels,
}

/// Arguments of `eval tcn`.
#[derive(Args, Debug)]
pub struct TcnEvalArgs {
    /// Checkpoint folder written by `train tcn` (e.g. checkpoints/tcn-mv-triplet/best_loss).
    #[arg(long, conflicts_with = "baseline")]
    pub checkpoint: Option<PathBuf>,
    /// Evaluate a baseline instead of a checkpoint.
    #[arg(long, value_enum)]
    pub baseline: Option<BaselineArg>,
    /// Test dataset.
    #[arg(long)]
    pub data: PathBuf,
    /// Expected embedding size (a checkpoint of another size is refused).
    #[arg(long)]
    pub embedding: Option<usize>,
    /// Write the report as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write PCA plots and a nearest-neighbour strip into this folder.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Diagnosis of the batch-norm train / eval gap: normalise with each (sequence, view)'s
    /// own statistics, as training batches (one sequence each) do, instead of the running
    /// averages that inference uses (transductive: not how a deployed TCN runs).
    #[arg(long, conflicts_with = "frame_stats")]
    pub batch_stats: bool,
    /// Normalise every frame by its own statistics (batch norm over one image: instance
    /// normalisation; causal, so usable as a reward at every step).
    #[arg(long)]
    pub frame_stats: bool,
}

/// Runs `eval tcn`.
pub fn eval(g: Global, a: TcnEvalArgs) -> Result<()> {
    let set = SequenceSet::load(&a.data).context("loading the test data")?;
    // On an autodiff device Burn's batch norm is in training mode: it normalises with the
    // batch's own statistics, and every (sequence, view) is embedded as one batch.
    let device = if a.batch_stats {
        Backend::Flex.train_device()?
    } else {
        Backend::Flex.device()?
    };
    let (embedder, what) = match (&a.checkpoint, a.baseline) {
        (Some(dir), _) => {
            let (net, _) = load_tcn(dir, &device, a.embedding)?;
            (
                Embedder::Net(Box::new(net), device),
                dir.display().to_string(),
            )
        }
        (None, Some(BaselineArg::Random)) => (Embedder::Random(32, g.seed), "random".into()),
        (None, Some(BaselineArg::Pixels)) => (Embedder::Pixels(16), "pixels".into()),
        (None, Some(BaselineArg::Untrained)) => {
            let cfg = TrainConfig::default().net_config(set.height, set.width);
            let net = closedloop_nets::device::try_seeded(&device, g.seed, || cfg.init(&device))?;
            (Embedder::Net(Box::new(net), device), "untrained".into())
        }
        (None, None) => bail!("give --checkpoint DIR or --baseline random|untrained|pixels"),
    };
    let embedder = if a.frame_stats {
        embedder.per_frame()
    } else {
        embedder
    };
    let (report, emb): (EvalReport, _) = evaluate(&set, &embedder, false)?;
    if report.alignment_error.is_none() && report.classification.is_none() {
        return Err(TcnError::Mismatch(format!(
            "{} has neither key frames nor attribute labels; nothing to evaluate",
            a.data.display()
        ))
        .into());
    }
    if let Some(dir) = &a.plots {
        std::fs::create_dir_all(dir)?;
        let [by_view, by_actor] = projections(&set, &emb, &what);
        by_view.render(&dir.join("pca_by_view.png"))?;
        by_actor.render(&dir.join("pca_by_embodiment.png"))?;
        let pours: Vec<usize> = (0..set.sequences.len())
            .filter(|&s| set.sequences[s].key_frames.is_some())
            .collect();
        if pours.len() >= 2 {
            neighbour_strip(
                &set,
                &emb,
                (pours[0], 0),
                (pours[1], set.views.len() - 1),
                10,
            )
            .render(&dir.join("neighbours.png"))?;
        }
    }
    if let Some(p) = &a.json {
        write_file(p, serde_json::to_string_pretty(&report)?.as_bytes())?;
    }
    if !g.quiet {
        println!("{what} on {}:", a.data.display());
        match report.alignment_error {
            Some(e) => println!(
                "  alignment error {:.1} % ({} video pairs)",
                100.0 * e,
                report.alignment_pairs
            ),
            None => println!("  alignment error: no sequences with key frames"),
        }
        if let Some(c) = &report.classification {
            println!("  classification error {:.1} % (mean of):", 100.0 * c.mean);
            for (n, e) in c.attributes.iter().zip(&c.per_attribute) {
                println!("    {n:<24} {:.1} %", 100.0 * e);
            }
        }
        println!("  {:.0} frames/s embedded", report.frames_per_s);
    }
    Ok(())
}
