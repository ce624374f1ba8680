//! Self-regression pose imitation (thesis Sec. 5.3.3, 5.4.3, Table 5.4): a joints decoder
//! on the TCN embedding predicts the robot's joints from an image. *Self* supervision
//! regresses the robot's own measured joints from images of the robot moving at random;
//! *Human* supervision regresses a small labelled set of the demonstrator's poses; *TC*
//! adds the multi-view time-contrastive loss on robot and human sequences alike, which is
//! what lets a decoder trained on the robot read the human. Evaluated on held-out human
//! sequences: the predicted robot joints against the human's pose (here the hand and the
//! gantry share coordinates — palm x, y, z and roll — so the human's pose *is* the joint
//! target). The thesis' 7-DoF arm imitating human arm poses is reduced to this 4-DoF
//! gantry; the decoder is linear.

use crate::TcnError;
use crate::dataset::{Sequence, SequenceSet};
use crate::model::images;
use crate::sampling::{FrameRef, multi_view};
use crate::train::{Method, TrainConfig};
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor};
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_nets::convert::{tensor, values};
use closedloop_nets::device::try_seeded;
use closedloop_nets::losses::{TRIPLET_MARGIN, triplet_semihard_loss};
use closedloop_nets::{Backend, Tcn};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Which losses train the decoder and the embedding (Table 5.4's rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Supervision {
    /// Regression on the robot's own joints only.
    Self_,
    /// Regression on the labelled human poses only.
    Human,
    /// Time-contrastive + self-regression.
    TcSelf,
    /// Time-contrastive + human regression.
    TcHuman,
    /// Time-contrastive + both regressions.
    TcHumanSelf,
}

impl Supervision {
    /// Every row, in the thesis' order.
    pub const ALL: [Supervision; 5] = [
        Supervision::Self_,
        Supervision::Human,
        Supervision::TcSelf,
        Supervision::TcHuman,
        Supervision::TcHumanSelf,
    ];

    /// Table 5.4's name.
    pub fn label(self) -> &'static str {
        match self {
            Supervision::Self_ => "Self",
            Supervision::Human => "Human",
            Supervision::TcSelf => "TC+Self",
            Supervision::TcHuman => "TC+Human",
            Supervision::TcHumanSelf => "TC+Human+Self",
        }
    }

    fn parts(self) -> (bool, bool, bool) {
        match self {
            Supervision::Self_ => (false, true, false),
            Supervision::Human => (false, false, true),
            Supervision::TcSelf => (true, true, false),
            Supervision::TcHuman => (true, false, true),
            Supervision::TcHumanSelf => (true, true, true),
        }
    }
}

/// The TCN and its joints decoder.
#[derive(Module, Debug)]
pub struct PoseModel {
    /// Embedding network.
    pub tcn: Tcn,
    /// Linear map embedding → standardised joints.
    pub decoder: Linear,
}

/// Joint-distance errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointError {
    /// Mean Euclidean error of the palm position (cm).
    pub position_cm: f64,
    /// Mean absolute roll error (degrees).
    pub roll_deg: f64,
    /// Mean over the four joints of |error| / the joint's standard deviation in the test
    /// poses (1 ≈ predicting the mean pose).
    pub normalised: f64,
}

/// Per-joint mean and standard deviation of `seqs`' poses.
fn moments(seqs: &[&Sequence]) -> Result<([f64; 4], [f64; 4]), TcnError> {
    let poses: Vec<[f64; 4]> = seqs
        .iter()
        .filter_map(|s| s.pose.as_ref())
        .flatten()
        .copied()
        .collect();
    if poses.is_empty() {
        return Err(TcnError::Mismatch(
            "no sequence has joint labels (pose)".into(),
        ));
    }
    let n = poses.len() as f64;
    let mean = [0, 1, 2, 3].map(|j| poses.iter().map(|p| p[j]).sum::<f64>() / n);
    let std = [0, 1, 2, 3].map(|j| {
        (poses.iter().map(|p| (p[j] - mean[j]).powi(2)).sum::<f64>() / n)
            .sqrt()
            .max(1e-6)
    });
    Ok((mean, std))
}

/// Errors of `predicted` against the sequences' own poses.
pub fn joint_error(
    test: &SequenceSet,
    predicted: &[Vec<[f64; 4]>],
) -> Result<JointError, TcnError> {
    let seqs: Vec<&Sequence> = test.sequences.iter().collect();
    let (_, std) = moments(&seqs)?;
    let (mut pos, mut roll, mut norm, mut n) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (seq, pred) in test.sequences.iter().zip(predicted) {
        let truth = seq.pose.as_ref().ok_or_else(|| {
            TcnError::Mismatch(format!("test sequence {} has no joint labels", seq.episode))
        })?;
        for (t, p) in truth.iter().zip(pred) {
            let d = [0, 1, 2, 3].map(|j| p[j] - t[j]);
            pos += 100.0 * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            roll += d[3].abs().to_degrees();
            norm += (0..4).map(|j| d[j].abs() / std[j]).sum::<f64>() / 4.0;
            n += 1.0;
        }
    }
    Ok(JointError {
        position_cm: pos / n.max(1.0),
        roll_deg: roll / n.max(1.0),
        normalised: norm / n.max(1.0),
    })
}

/// A trained model with the label scaling it predicts in.
pub struct PoseOutcome {
    /// The model (inference copy).
    pub model: PoseModel,
    /// Label mean and standard deviation.
    pub scale: ([f64; 4], [f64; 4]),
    /// (step, loss) every 50 steps.
    pub curve: Vec<(usize, f64)>,
}

fn regression_batch(
    pool: &[(usize, &Sequence)],
    n: usize,
    views: usize,
    rng: &mut impl RngExt,
    scale: &([f64; 4], [f64; 4]),
) -> (Vec<FrameRef>, Vec<f32>) {
    let (mut frames, mut y) = (Vec::with_capacity(n), Vec::with_capacity(4 * n));
    for _ in 0..n {
        let (seq, s) = pool[rng.random_range(0..pool.len())];
        let t = rng.random_range(0..s.len());
        frames.push(FrameRef {
            seq,
            view: rng.random_range(0..views),
            t,
        });
        let p = s.pose.as_ref().map_or([0.0; 4], |p| p[t]);
        y.extend((0..4).map(|j| ((p[j] - scale.0[j]) / scale.1[j]) as f32));
    }
    (frames, y)
}

/// Trains one row of Table 5.4 on `set` (robot and human sequences), using the human
/// sequences whose indices are in `labelled_human` for human supervision.
pub fn train_pose(
    set: &SequenceSet,
    labelled_human: &[usize],
    supervision: Supervision,
    config: &TrainConfig,
    backend: Backend,
) -> Result<PoseOutcome, TcnError> {
    let (tc, own, human) = supervision.parts();
    let is_robot =
        |s: &Sequence| s.spec.map(|p| p.actor) == Some(closedloop_sim::task::PourActor::Robot);
    let mut pool: Vec<(usize, &Sequence)> = Vec::new();
    for (i, s) in set.sequences.iter().enumerate() {
        if (own && is_robot(s)) || (human && labelled_human.contains(&i) && !is_robot(s)) {
            pool.push((i, s));
        }
    }
    if pool.is_empty() {
        return Err(TcnError::Mismatch(format!(
            "{}: no sequence to regress on",
            supervision.label()
        )));
    }
    let scale = moments(&pool.iter().map(|p| p.1).collect::<Vec<_>>())?;
    let device = backend.train_device()?;
    let seeds = SeedSeq::new(config.seed);
    let net_config = TrainConfig {
        method: Method::MvTriplet,
        ..config.clone()
    }
    .net_config(set.height, set.width);
    let mut model = try_seeded(
        &device,
        seeds.child(0),
        || -> Result<PoseModel, TcnError> {
            Ok(PoseModel {
                tcn: net_config.init(&device)?,
                decoder: LinearConfig::new(config.embedding, 4).init(&device),
            })
        },
    )?;
    let mut optim = AdamConfig::new().init();
    let mut rng = rng_from_seed(seeds.child(1));
    let mut curve = Vec::new();
    let mut acc = 0.0;
    for step in 1..=config.steps {
        let (frames, y) = regression_batch(&pool, config.batch, set.views.len(), &mut rng, &scale);
        let pred = model
            .decoder
            .forward(model.tcn.forward(images(set, &frames, &device)?)?);
        let target = tensor(y, [frames.len(), 4], &device)?;
        let mut loss = (pred - target).square().mean();
        if tc {
            let b = multi_view(set, config.batch, &mut rng)?;
            let all: Vec<FrameRef> = b.anchors.iter().chain(&b.positives).copied().collect();
            let labels: Vec<i64> = b.labels.iter().chain(&b.labels).copied().collect();
            let e = model.tcn.forward(images(set, &all, &device)?)?;
            loss = loss + triplet_semihard_loss(e, &labels, TRIPLET_MARGIN)?;
        }
        let l = f64::from(values(loss.clone().detach())?[0]);
        if !l.is_finite() {
            return Err(TcnError::NonFinite {
                what: format!("{} loss", supervision.label()),
                step,
            });
        }
        acc += l;
        let grads = GradientsParams::from_grads(loss.backward(), &model);
        model = optim.step(config.learning_rate, model, grads);
        if step % 50 == 0 || step == config.steps {
            curve.push((step, acc / ((step - 1) % 50 + 1) as f64));
            acc = 0.0;
        }
    }
    Ok(PoseOutcome {
        model: model.valid(),
        scale,
        curve,
    })
}

/// Predicted joints for every frame of view `view` of every sequence of `set`.
pub fn predict(
    outcome: &PoseOutcome,
    set: &SequenceSet,
    view: usize,
    device: &Device,
) -> Result<Vec<Vec<[f64; 4]>>, TcnError> {
    let mut out = Vec::with_capacity(set.sequences.len());
    for (s, seq) in set.sequences.iter().enumerate() {
        let mut per = Vec::with_capacity(seq.len());
        let refs: Vec<FrameRef> = (0..seq.len())
            .map(|t| FrameRef { seq: s, view, t })
            .collect();
        for chunk in refs.chunks(64) {
            let p: Tensor<2> = outcome
                .model
                .decoder
                .forward(outcome.model.tcn.forward(images(set, chunk, device)?)?);
            let v = values(p)?;
            per.extend(v.chunks(4).map(|r| {
                [0, 1, 2, 3].map(|j| f64::from(r[j]) * outcome.scale.1[j] + outcome.scale.0[j])
            }));
        }
        out.push(per);
    }
    Ok(out)
}
