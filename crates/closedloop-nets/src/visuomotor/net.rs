//! The visuomotor network module (layout in [`super::config`]).

use super::VisuomotorConfig;
use crate::NetsError;
use crate::convert::expect_dims;
use crate::spatial_softmax::{SpatialSoftArgmax, SpatialSoftArgmaxConfig};
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::pool::{MaxPool2d, MaxPool2dConfig};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Int, Tensor, TensorData};

/// Fig. 2.2's network. Tensor names (checkpoints): `conv1`, `stages.{k}`, `taps.{k}`,
/// `points_conv`, `softmax.log_temperature`, `pose_head`, `policy.{k}`.
#[derive(Module, Debug)]
pub struct VisuomotorNet {
    /// 3×3 stride-2 conv.
    pub conv1: Conv2d,
    /// 3×3 convs of the stages.
    pub stages: Vec<Conv2d>,
    /// 1×1 skip convs, one per stage.
    pub taps: Vec<Conv2d>,
    /// Final 1×1 conv to the soft-argmax maps.
    pub points_conv: Conv2d,
    /// Spatial soft-argmax.
    pub softmax: SpatialSoftArgmax,
    /// Pose-regression head (pre-training).
    pub pose_head: Linear,
    /// Torque head: hidden layers then the output layer.
    pub policy: Vec<Linear>,
    #[module(skip)]
    pool: MaxPool2d,
    #[module(skip)]
    input: [usize; 3],
    #[module(skip)]
    skip_size: [usize; 2],
    #[module(skip)]
    state_dim: usize,
}

impl VisuomotorConfig {
    /// Builds the network on `device`, or explains why the config cannot be built.
    pub fn init(&self, device: &Device) -> Result<VisuomotorNet, NetsError> {
        let sizes = self.sizes()?;
        let conv = |i: usize, o: usize, k: usize, s: usize| {
            Conv2dConfig::new([i, o], [k, k])
                .with_stride([s, s])
                .init(device)
        };
        let stages = (0..self.stages)
            .map(|k| {
                let i = if k == 0 {
                    self.conv1_channels
                } else {
                    self.stage_channels
                };
                conv(i, self.stage_channels, 3, 1)
            })
            .collect();
        let taps = (0..self.stages)
            .map(|_| conv(self.stage_channels, self.stage_channels, 1, 1))
            .collect();
        let mut widths = vec![self.policy_input()];
        widths.extend(&self.hidden);
        widths.push(self.action_dim);
        let policy = widths
            .windows(2)
            .map(|w| LinearConfig::new(w[0], w[1]).init(device))
            .collect();
        Ok(VisuomotorNet {
            conv1: conv(self.channels, self.conv1_channels, 3, 2),
            stages,
            taps,
            points_conv: conv(self.stage_channels, self.feature_maps, 1, 1),
            softmax: SpatialSoftArgmaxConfig::new()
                .with_temperature(self.softmax_temperature)
                .with_learn_temperature(self.learn_temperature)
                .init(device),
            pose_head: LinearConfig::new(self.feature_points(), self.pose_dim).init(device),
            policy,
            pool: MaxPool2dConfig::new([2, 2]).init(),
            input: [self.channels, self.height, self.width],
            skip_size: [sizes.stages[0].0, sizes.stages[0].1],
            state_dim: self.state_dim,
        })
    }
}

/// Nearest-neighbour resize with PyTorch's `nearest` rule: source index `floor(i·in/out)`.
fn upscale_nearest(x: Tensor<4>, size: [usize; 2]) -> Tensor<4> {
    let [_, _, h, w] = x.dims();
    if [h, w] == size {
        return x;
    }
    let device = x.device();
    let index = |n_in: usize, n_out: usize| {
        let idx: Vec<i64> = (0..n_out).map(|i| (i * n_in / n_out) as i64).collect();
        Tensor::<1, Int>::from_data(TensorData::new(idx, [n_out]), &device)
    };
    x.select(2, index(h, size[0])).select(3, index(w, size[1]))
}

impl VisuomotorNet {
    /// Checks an image batch against the configured channels and size.
    pub fn check_images(&self, what: &str, images: &Tensor<4>) -> Result<(), NetsError> {
        let [c, h, w] = self.input;
        expect_dims(what, images, [None, Some(c), Some(h), Some(w)])
    }

    /// The summed skip-connection maps after the final 1×1 conv (before the soft-argmax).
    ///
    /// # Shapes
    /// - `images`: `[batch, channels, height, width]`, values as the caller normalised them
    /// - output: `[batch, feature_maps, skip_h, skip_w]` (125×157 for the thesis preset)
    pub fn feature_maps(&self, images: Tensor<4>) -> Tensor<4> {
        let mut x = relu(self.conv1.forward(images));
        let mut sum: Option<Tensor<4>> = None;
        for (k, (stage, tap)) in self.stages.iter().zip(&self.taps).enumerate() {
            if k > 0 {
                x = self.pool.forward(x);
            }
            x = relu(stage.forward(x));
            let t = upscale_nearest(relu(tap.forward(x.clone())), self.skip_size);
            sum = Some(match sum {
                Some(s) => s + t,
                None => t,
            });
        }
        let sum = sum.expect("config guarantees at least one stage");
        relu(self.points_conv.forward(sum))
    }

    /// Feature points of an image batch.
    ///
    /// # Shapes
    /// - `images`: `[batch, channels, height, width]`
    /// - output: `[batch, 2 * feature_maps]` in [-1, 1], `(x, y)` per map
    pub fn feature_points(&self, images: Tensor<4>) -> Tensor<2> {
        self.softmax.forward(self.feature_maps(images))
    }

    /// Pose prediction for pre-training.
    ///
    /// # Shapes
    /// - `images`: `[batch, channels, height, width]`
    /// - output: `[batch, pose_dim]`
    pub fn pose(&self, images: Tensor<4>) -> Tensor<2> {
        self.pose_head.forward(self.feature_points(images))
    }

    /// Torques from precomputed feature points (the frozen-trunk training path).
    ///
    /// # Shapes
    /// - `points`, `first_points`: `[batch, 2 * feature_maps]`
    /// - `state`: `[batch, state_dim]`
    /// - output: `[batch, action_dim]`
    pub fn policy_from_points(
        &self,
        points: Tensor<2>,
        first_points: Tensor<2>,
        state: Tensor<2>,
    ) -> Tensor<2> {
        let mut x = Tensor::cat(vec![points, first_points, state], 1);
        let last = self.policy.len() - 1;
        for (k, layer) in self.policy.iter().enumerate() {
            x = layer.forward(x);
            if k < last {
                x = relu(x);
            }
        }
        x
    }

    /// Torques from the current image, the episode's first image and the robot state,
    /// with the inputs' shapes checked.
    ///
    /// # Shapes
    /// - `images`, `first_images`: `[batch, channels, height, width]`
    /// - `state`: `[batch, state_dim]`
    /// - output: `[batch, action_dim]`
    pub fn forward(
        &self,
        images: Tensor<4>,
        first_images: Tensor<4>,
        state: Tensor<2>,
    ) -> Result<Tensor<2>, NetsError> {
        self.check_images("image", &images)?;
        self.check_images("first image", &first_images)?;
        let b = images.dims()[0];
        expect_dims("first image", &first_images, [Some(b), None, None, None])?;
        expect_dims("robot state", &state, [Some(b), Some(self.state_dim)])?;
        let p = self.feature_points(images);
        let p0 = self.feature_points(first_images);
        Ok(self.policy_from_points(p, p0, state))
    }

    /// The same network with the conv trunk (everything before the heads) frozen: its
    /// parameters take no gradients, as in the thesis' policy phase.
    pub fn freeze_trunk(mut self) -> Self {
        self.conv1 = self.conv1.no_grad();
        self.stages = self.stages.into_iter().map(|s| s.no_grad()).collect();
        self.taps = self.taps.into_iter().map(|s| s.no_grad()).collect();
        self.points_conv = self.points_conv.no_grad();
        self.softmax = self.softmax.no_grad();
        self
    }
}
