//! Training a TCN by one of the self-supervised objectives of thesis Sec. 5.3.1 / 5.4.1
//! (multi-view with triplet, npairs or lifted-structured loss; single-view triplets;
//! shuffle & learn) with Adam, and model selection on a validation set both ways of
//! Tables 5.1 / 5.2: the lowest validation loss (fixed, seeded validation batches of the
//! same objective) and the lowest validation classification error (1-NN attributes).
//! It returns the two selected nets' tensors and the learning curve; writing them is the
//! caller's. It does not augment images.

use crate::TcnError;
use crate::batches::Batch;
use crate::dataset::SequenceSet;
use crate::metrics::classification_error;
use crate::model::{Embedder, TcnModel};
use crate::train_resume::{TrainProgress, TrainSnapshot};
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_nets::convert::values;
use closedloop_nets::device::try_seeded;
use closedloop_nets::train_state::{optimizer_bytes, optimizer_from, param_ids, with_param_ids};
use closedloop_nets::{
    Backend, NamedTensors, OrderClassifierConfig, TcnConfig, load_named, named_tensors,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The training objective.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Multi-view TCN, triplet loss with semi-hard mining.
    MvTriplet,
    /// Multi-view TCN, npairs loss.
    MvNpairs,
    /// Multi-view TCN, lifted structured loss.
    MvLifted,
    /// Single-view TCN (explicit triplets).
    SvTriplet,
    /// Shuffle & learn.
    ShuffleLearn,
}

impl Method {
    /// Every method, in the thesis' table order.
    pub const ALL: [Method; 5] = [
        Method::ShuffleLearn,
        Method::SvTriplet,
        Method::MvLifted,
        Method::MvNpairs,
        Method::MvTriplet,
    ];

    /// From the CLI's `--views multi|single` and `--loss triplet|npairs|lifted|shuffle`.
    pub fn parse(views: &str, loss: &str) -> Result<Self, TcnError> {
        match (views, loss) {
            ("multi", "triplet") => Ok(Method::MvTriplet),
            ("multi", "npairs") => Ok(Method::MvNpairs),
            ("multi", "lifted") => Ok(Method::MvLifted),
            ("single", "triplet") => Ok(Method::SvTriplet),
            (_, "shuffle") | (_, "shuffle-learn") => Ok(Method::ShuffleLearn),
            _ => Err(TcnError::Config(format!(
                "no method for --views {views} --loss {loss}: multi-view takes \
                 triplet|npairs|lifted, single-view takes triplet, and --loss shuffle is \
                 shuffle & learn"
            ))),
        }
    }

    /// A short name (`mv-triplet`).
    pub fn label(self) -> &'static str {
        match self {
            Method::MvTriplet => "mv-triplet",
            Method::MvNpairs => "mv-npairs",
            Method::MvLifted => "mv-lifted",
            Method::SvTriplet => "sv-triplet",
            Method::ShuffleLearn => "shuffle-learn",
        }
    }

    /// Whether the embedding is L2-normalised (the margin losses; npairs regularises the
    /// norm instead).
    pub fn normalized(self) -> bool {
        self != Method::MvNpairs
    }
}

/// Settings of one training run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrainConfig {
    /// Objective.
    pub method: Method,
    /// Optimiser steps.
    pub steps: usize,
    /// Pairs (multi-view) or tuples (single-view, shuffle & learn) per step.
    pub batch: usize,
    /// Adam step size.
    pub learning_rate: f64,
    /// Validate every n steps (and after the last).
    pub eval_every: usize,
    /// Validation batches for the validation loss.
    pub val_batches: usize,
    /// TCN width multiplier.
    pub width_multiplier: f64,
    /// Embedding size.
    pub embedding: usize,
    /// Single-view positive range (s); negatives lie beyond twice it.
    pub positive_s: f64,
    /// Shuffle & learn window: minimum and maximum span (s) of the three frames (Misra's
    /// 15 and 60 frames at 30 fps).
    pub shuffle_span_s: (f64, f64),
    /// Shuffle & learn's fraction of negative tuples.
    pub negative_ratio: f64,
    /// Sequences each batch is drawn from (the batch is split evenly between them). A
    /// multi-view loss is computed per sequence and averaged, so negatives stay temporal
    /// neighbours of one sequence; all frames share one forward pass, so batch norm's
    /// training statistics span that many sequences' appearances. With 1 (one sequence
    /// per batch) those statistics are one sequence's, unlike the running averages used at
    /// inference.
    pub batch_sequences: usize,
    /// Seed of the initialisation and the sampling.
    pub seed: u64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            method: Method::MvTriplet,
            steps: 600,
            batch: 16,
            learning_rate: 1e-3,
            eval_every: 100,
            val_batches: 8,
            width_multiplier: 0.25,
            embedding: 32,
            positive_s: 0.2,
            shuffle_span_s: (0.5, 2.0),
            negative_ratio: 0.75,
            batch_sequences: 1,
            seed: 0,
        }
    }
}

/// One validation point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalPoint {
    /// Steps done.
    pub step: usize,
    /// Mean training loss since the previous point.
    pub train_loss: f64,
    /// Validation loss.
    pub val_loss: f64,
    /// Validation classification error (mean of the attributes), when labelled.
    pub val_classification: Option<f64>,
}

/// What a run returns.
pub struct TrainOutcome {
    /// The net config (architecture) of the tensors.
    pub net_config: TcnConfig,
    /// Learning curve.
    pub curve: Vec<EvalPoint>,
    /// Step and tensors of the lowest validation loss.
    pub best_loss: (usize, NamedTensors),
    /// Step and tensors of the lowest validation classification error (the loss-selected
    /// net when the validation data have no labels).
    pub best_classification: (usize, NamedTensors),
    /// Training throughput (images through forward + backward per second).
    pub images_per_s: f64,
    /// Wall time of the run (s).
    pub wall_s: f64,
}

impl TrainConfig {
    /// The architecture for images of `height × width`.
    pub fn net_config(&self, height: usize, width: usize) -> TcnConfig {
        TcnConfig::new(height, width)
            .with_width_multiplier(self.width_multiplier)
            .with_embedding(self.embedding)
            .with_normalize(self.method.normalized())
    }

    /// Checks that `set` can feed this objective (views, sequence lengths), before any
    /// work is done.
    pub fn check_data(&self, set: &SequenceSet) -> Result<(), TcnError> {
        let mut rng = rng_from_seed(0);
        self.sample(set, &mut rng).map(|_| ())
    }
}

/// Trains on `train`, selecting on `val`; `progress(step, total, last point)` after every
/// validation.
pub fn train(
    train: &SequenceSet,
    val: &SequenceSet,
    config: &TrainConfig,
    backend: Backend,
    progress: &mut dyn FnMut(usize, usize, &EvalPoint),
) -> Result<TrainOutcome, TcnError> {
    train_from(train, val, config, backend, None, progress, &mut |_| Ok(()))
}

/// As [`train`], continuing from `resume` (a snapshot of a run with the same settings and
/// data) when given, and handing `save` a snapshot after every validation.
pub fn train_from(
    train: &SequenceSet,
    val: &SequenceSet,
    config: &TrainConfig,
    backend: Backend,
    resume: Option<&TrainSnapshot>,
    progress: &mut dyn FnMut(usize, usize, &EvalPoint),
    save: &mut dyn FnMut(TrainSnapshot) -> Result<(), TcnError>,
) -> Result<TrainOutcome, TcnError> {
    if config.steps == 0
        || config.batch < 2
        || config.learning_rate.is_nan()
        || config.learning_rate <= 0.0
    {
        return Err(TcnError::Config(
            "steps must be ≥ 1, batch ≥ 2 and learning_rate > 0".into(),
        ));
    }
    if (train.width, train.height, &train.views) != (val.width, val.height, &val.views) {
        return Err(TcnError::Mismatch(format!(
            "training data are {}x{} with views {:?}, validation data {}x{} with views {:?}",
            train.width, train.height, train.views, val.width, val.height, val.views
        )));
    }
    config.check_data(train)?;
    config.check_data(val)?;
    let started = Instant::now();
    let device = backend.train_device()?;
    let seeds = SeedSeq::new(config.seed);
    let net_config = config.net_config(train.height, train.width);
    let mut model = try_seeded(&device, seeds.child(0), || -> Result<TcnModel, TcnError> {
        Ok(TcnModel {
            tcn: net_config.init(&device)?,
            order: (config.method == Method::ShuffleLearn)
                .then(|| OrderClassifierConfig::new(config.embedding).init(&device)),
        })
    })?;
    let mut optim = AdamConfig::new().init();
    let mut rng = rng_from_seed(seeds.child(1));
    let mut val_rng = rng_from_seed(seeds.child(2));
    let val_batches: Vec<Batch> = (0..config.val_batches.max(1))
        .map(|_| config.sample(val, &mut val_rng))
        .collect::<Result<_, _>>()?;
    let labelled = val.require_labels().is_ok();
    let inner = device.clone().inner();
    let mut curve = Vec::new();
    let (mut best_loss, mut best_class) = ((f64::INFINITY, 0, None), (f64::INFINITY, 0, None));
    let (mut train_s, mut train_images) = (0.0, 0usize);
    let (mut acc, mut acc_n) = (0.0, 0usize);
    let (mut first, mut wall_before) = (1, 0.0);
    if let Some(snap) = resume {
        let p = &snap.progress;
        if p.step >= config.steps {
            return Err(TcnError::Config(format!(
                "the saved run is at step {}, the run has {} steps: nothing to resume",
                p.step, config.steps
            )));
        }
        model = with_param_ids(load_named(model, &snap.model)?, &p.param_ids)?;
        optim = optimizer_from(optim, &snap.optimizer)?;
        rng = p.rng.clone();
        curve.clone_from(&p.curve);
        best_loss = (p.best_loss.0, p.best_loss.1, Some(snap.best_loss.clone()));
        if let (Some((c, at)), Some(t)) = (p.best_classification, &snap.best_classification) {
            best_class = (c, at, Some(t.clone()));
        }
        (train_s, train_images, wall_before, first) =
            (p.train_s, p.train_images, p.wall_s, p.step + 1);
    }
    for step in first..=config.steps {
        let batch = config.sample(train, &mut rng)?;
        let t0 = Instant::now();
        let (loss, n_images) = config.loss(&model, train, &batch, &device)?;
        let l = f64::from(values(loss.clone().detach())?[0]);
        if !l.is_finite() {
            return Err(TcnError::NonFinite {
                what: format!("{} loss", config.method.label()),
                step,
            });
        }
        let grads = GradientsParams::from_grads(loss.backward(), &model);
        model = optim.step(config.learning_rate, model, grads);
        train_s += t0.elapsed().as_secs_f64();
        train_images += n_images;
        acc += l;
        acc_n += 1;
        if step % config.eval_every.max(1) == 0 || step == config.steps {
            let valid = model.valid();
            let mut vl = 0.0;
            for b in &val_batches {
                vl += f64::from(values(config.loss(&valid, val, b, &inner)?.0)?[0]);
            }
            let val_loss = vl / val_batches.len() as f64;
            let val_classification = if labelled {
                let emb =
                    Embedder::Net(Box::new(valid.tcn.clone()), inner.clone()).embed_set(val)?;
                Some(classification_error(val, &emb)?.mean)
            } else {
                None
            };
            let point = EvalPoint {
                step,
                train_loss: acc / acc_n.max(1) as f64,
                val_loss,
                val_classification,
            };
            (acc, acc_n) = (0.0, 0);
            if val_loss < best_loss.0 {
                best_loss = (val_loss, step, Some(named_tensors(&valid.tcn)?));
            }
            if let Some(c) = val_classification.filter(|c| *c < best_class.0) {
                best_class = (c, step, Some(named_tensors(&valid.tcn)?));
            }
            progress(step, config.steps, &point);
            curve.push(point);
            save(TrainSnapshot {
                progress: TrainProgress {
                    step,
                    rng: rng.clone(),
                    curve: curve.clone(),
                    best_loss: (best_loss.0, best_loss.1),
                    best_classification: best_class
                        .2
                        .is_some()
                        .then_some((best_class.0, best_class.1)),
                    train_s,
                    train_images,
                    wall_s: wall_before + started.elapsed().as_secs_f64(),
                    param_ids: param_ids(&model),
                },
                model: named_tensors(&model)?,
                best_loss: best_loss.2.clone().unwrap_or_default(),
                best_classification: best_class.2.clone(),
                optimizer: optimizer_bytes(&optim)?,
            })?;
        }
    }
    let loss_pick = (best_loss.1, best_loss.2.unwrap_or_default());
    let class_pick = match best_class.2 {
        Some(t) => (best_class.1, t),
        None => loss_pick.clone(),
    };
    Ok(TrainOutcome {
        net_config,
        curve,
        best_loss: loss_pick,
        best_classification: class_pick,
        images_per_s: train_images as f64 / train_s.max(1e-9),
        wall_s: wall_before + started.elapsed().as_secs_f64(),
    })
}
