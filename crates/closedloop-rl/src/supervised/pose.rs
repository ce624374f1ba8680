//! Pose pre-training of the visuomotor net (thesis Sec. 2.4.4): the conv trunk and the pose
//! head are trained by SGD with momentum on the squared Euclidean error between predicted
//! and labelled poses (points rigidly attached to the object / end-effector, metres).
//! Images arrive as decoded `[3, H, W]` floats in [0, 1]; reading datasets is the caller's.

use crate::RlError;
use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer, SgdConfig, momentum::MomentumConfig};
use burn::tensor::{Device, Tensor};
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_nets::convert::{tensor, values};
use closedloop_nets::device::try_seeded;
use closedloop_nets::{Backend, NamedTensors, VisuomotorConfig, VisuomotorNet, named_tensors};
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Settings of [`PoseTrainer`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PoseTrainConfig {
    /// SGD step size.
    pub learning_rate: f64,
    /// SGD momentum.
    pub momentum: f64,
    /// Minibatch size.
    pub batch: usize,
    /// Seed of the initialisation and of the minibatch order.
    pub seed: u64,
}

impl Default for PoseTrainConfig {
    fn default() -> Self {
        Self {
            learning_rate: 0.01,
            momentum: 0.9,
            batch: 16,
            seed: 0,
        }
    }
}

/// Held-out pose error.
#[derive(Debug, Clone, Serialize)]
pub struct PoseError {
    /// Root-mean-square error per label dimension, metres.
    pub rmse_m: f64,
    /// Mean Euclidean error per 3-D point (labels grouped in threes; per 2-D point when
    /// the label width is even and not a multiple of 3), metres.
    pub mean_point_error_m: f64,
}

/// A pose-regression learner.
pub struct PoseTrainer {
    net: VisuomotorNet,
    optim: ModuleOptimizer,
    config: PoseTrainConfig,
    rng: ChaCha8Rng,
    device: Device,
    shape: [usize; 3],
}

impl PoseTrainer {
    /// A learner for `net_config` (its `pose_dim` is the label width).
    pub fn new(
        net_config: &VisuomotorConfig,
        config: PoseTrainConfig,
        backend: Backend,
    ) -> Result<Self, RlError> {
        if config.batch == 0 || config.learning_rate.is_nan() || config.learning_rate <= 0.0 {
            return Err(RlError::Config(
                "batch must be ≥ 1 and learning_rate > 0".into(),
            ));
        }
        let device = backend.train_device()?;
        let seeds = SeedSeq::new(config.seed);
        let net = try_seeded(&device, seeds.child(0), || net_config.init(&device))?;
        let optim = SgdConfig::new()
            .with_momentum(Some(
                MomentumConfig::new()
                    .with_momentum(config.momentum)
                    .with_dampening(0.0),
            ))
            .init();
        Ok(Self {
            net,
            optim,
            rng: rng_from_seed(seeds.child(1)),
            config,
            device,
            shape: [net_config.channels, net_config.height, net_config.width],
        })
    }

    fn batch(
        &self,
        images: &[&[f32]],
        labels: &[&[f64]],
    ) -> Result<(Tensor<4>, Tensor<2>), RlError> {
        let [c, h, w] = self.shape;
        let b = images.len();
        let flat: Vec<f32> = images.iter().flat_map(|i| i.iter().copied()).collect();
        let d = labels[0].len();
        let y: Vec<f32> = labels
            .iter()
            .flat_map(|l| l.iter().map(|&v| v as f32))
            .collect();
        Ok((
            tensor(flat, [b, c, h, w], &self.device)?,
            tensor(y, [b, d], &self.device)?,
        ))
    }

    /// One epoch over `(images, labels)` in shuffled minibatches; returns the mean loss
    /// (squared Euclidean error per sample). A non-finite loss stops with the epoch's index
    /// and keeps the net as it was before that minibatch.
    pub fn epoch(
        &mut self,
        images: &[Vec<f32>],
        labels: &[Vec<f64>],
        epoch: usize,
    ) -> Result<f64, RlError> {
        let mut order: Vec<usize> = (0..images.len()).collect();
        order.shuffle(&mut self.rng);
        let (mut total, mut n) = (0.0, 0.0);
        for chunk in order.chunks(self.config.batch) {
            let imgs: Vec<&[f32]> = chunk.iter().map(|&i| images[i].as_slice()).collect();
            let labs: Vec<&[f64]> = chunk.iter().map(|&i| labels[i].as_slice()).collect();
            let (x, y) = self.batch(&imgs, &labs)?;
            let loss = (self.net.pose(x) - y).square().sum_dim(1).mean();
            let l = f64::from(values(loss.clone().detach())?[0]);
            if !l.is_finite() {
                return Err(RlError::NonFinite {
                    what: "pose loss".into(),
                    iteration: epoch,
                });
            }
            total += l * chunk.len() as f64;
            n += chunk.len() as f64;
            let grads = GradientsParams::from_grads(loss.backward(), &self.net);
            self.net = self
                .optim
                .step(self.config.learning_rate, self.net.clone(), grads);
        }
        Ok(total / n.max(1.0))
    }

    /// Pose error on `(images, labels)` (no training).
    pub fn evaluate(&self, images: &[Vec<f32>], labels: &[Vec<f64>]) -> Result<PoseError, RlError> {
        let net = self.net.valid();
        let (mut sq, mut pt, mut count, mut points) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let d = labels.first().map_or(0, Vec::len);
        let group = if d.is_multiple_of(3) {
            3
        } else if d.is_multiple_of(2) {
            2
        } else {
            1
        };
        let [c, h, w] = self.shape;
        let device = self.device.clone().inner();
        for (imgs, labs) in images.chunks(32).zip(labels.chunks(32)) {
            let flat: Vec<f32> = imgs.iter().flat_map(|i| i.iter().copied()).collect();
            let x = tensor(flat, [imgs.len(), c, h, w], &device)?;
            let pred = values(net.pose(x))?;
            for (p, l) in pred.chunks(d).zip(labs) {
                for (pg, lg) in p.chunks(group).zip(l.chunks(group)) {
                    let e2: f64 = pg
                        .iter()
                        .zip(lg)
                        .map(|(a, b)| (f64::from(*a) - b).powi(2))
                        .sum();
                    sq += e2;
                    pt += e2.sqrt();
                    points += 1.0;
                }
                count += d as f64;
            }
        }
        Ok(PoseError {
            rmse_m: (sq / count.max(1.0)).sqrt(),
            mean_point_error_m: pt / points.max(1.0),
        })
    }

    /// The net's parameters under PyTorch-style names.
    pub fn named_tensors(&self) -> Result<NamedTensors, RlError> {
        Ok(named_tensors(&self.net.valid())?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Images whose single bright 3×3 patch sits at a known place; the label is that place.
    /// 15 epochs must halve the held-out error (measured: 0.245 → 0.05 m).
    #[test]
    fn learns_where_a_bright_patch_is() {
        let cfg = VisuomotorConfig::small().with_pose_dim(2);
        let (h, w) = (cfg.height, cfg.width);
        let mut rng = rng_from_seed(5);
        let make = |rng: &mut ChaCha8Rng, n: usize| {
            use rand::RngExt;
            let mut imgs = Vec::new();
            let mut labs = Vec::new();
            for _ in 0..n {
                let (r, c) = (rng.random_range(8..h - 8), rng.random_range(8..w - 8));
                let mut img = vec![0.0f32; 3 * h * w];
                for ch in 0..3 {
                    for dr in 0..3 {
                        for dc in 0..3 {
                            img[ch * h * w + (r + dr) * w + c + dc] = 1.0;
                        }
                    }
                }
                imgs.push(img);
                labs.push(vec![c as f64 / w as f64 - 0.5, r as f64 / h as f64 - 0.5]);
            }
            (imgs, labs)
        };
        let (xs, ys) = make(&mut rng, 96);
        let (xt, yt) = make(&mut rng, 32);
        let mut t = PoseTrainer::new(
            &cfg,
            PoseTrainConfig {
                seed: 2,
                learning_rate: 0.05,
                ..Default::default()
            },
            Backend::Flex,
        )
        .expect("trainer");
        let before = t.evaluate(&xt, &yt).expect("eval").rmse_m;
        for e in 0..15 {
            t.epoch(&xs, &ys, e).expect("epoch");
        }
        let after = t.evaluate(&xt, &yt).expect("eval").rmse_m;
        assert!(after < 0.5 * before, "rmse {before} -> {after}");
    }
}
