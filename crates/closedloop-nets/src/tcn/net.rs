//! The TCN module (see [`super`]). The trunk keeps torchvision's attribute names, which the
//! `Module` derive also uses as local variable names, hence the module-wide allow.
#![allow(non_snake_case)]

use super::TcnConfig;
use super::blocks::{BasicConv2d, InceptionA, scaled};
use crate::NetsError;
use crate::convert::expect_dims;
use crate::spatial_softmax::{SpatialSoftArgmax, SpatialSoftArgmaxConfig};
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::pool::{MaxPool2d, MaxPool2dConfig};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};

/// Inception-v3 up to Mixed_5d, with torchvision's attribute names (so that the tensor
/// names of a torchvision `state_dict` match one to one).
#[allow(non_snake_case)]
#[derive(Module, Debug)]
pub struct InceptionTrunk {
    /// 3×3 stride 2, 32 maps.
    pub Conv2d_1a_3x3: BasicConv2d,
    /// 3×3, 32 maps.
    pub Conv2d_2a_3x3: BasicConv2d,
    /// 3×3 padded, 64 maps.
    pub Conv2d_2b_3x3: BasicConv2d,
    /// 1×1, 80 maps.
    pub Conv2d_3b_1x1: BasicConv2d,
    /// 3×3, 192 maps.
    pub Conv2d_4a_3x3: BasicConv2d,
    /// InceptionA, 32 pool features.
    pub Mixed_5b: InceptionA,
    /// InceptionA, 64 pool features.
    pub Mixed_5c: InceptionA,
    /// InceptionA, 64 pool features.
    pub Mixed_5d: InceptionA,
    #[module(skip)]
    pool: MaxPool2d,
}

impl InceptionTrunk {
    /// The trunk at width multiplier `w`; returns it and its output channels.
    pub fn new(w: f64, device: &Device) -> (Self, usize) {
        let c = |n| scaled(n, w);
        let m5b = InceptionA::out_channels(32, w);
        let m5c = InceptionA::out_channels(64, w);
        let trunk = Self {
            Conv2d_1a_3x3: BasicConv2d::new(3, c(32), 3, 2, 0, device),
            Conv2d_2a_3x3: BasicConv2d::new(c(32), c(32), 3, 1, 0, device),
            Conv2d_2b_3x3: BasicConv2d::new(c(32), c(64), 3, 1, 1, device),
            Conv2d_3b_1x1: BasicConv2d::new(c(64), c(80), 1, 1, 0, device),
            Conv2d_4a_3x3: BasicConv2d::new(c(80), c(192), 3, 1, 0, device),
            Mixed_5b: InceptionA::new(c(192), 32, w, device),
            Mixed_5c: InceptionA::new(m5b, 64, w, device),
            Mixed_5d: InceptionA::new(m5c, 64, w, device),
            pool: MaxPool2dConfig::new([3, 3]).with_strides([2, 2]).init(),
        };
        (trunk, InceptionA::out_channels(64, w))
    }

    /// Spatial size after the trunk for an `h × w` input (None when it collapses).
    pub fn output_size(h: usize, w: usize) -> Option<(usize, usize)> {
        let conv =
            |n: usize, k: usize, s: usize, p: usize| (n + 2 * p).checked_sub(k).map(|m| m / s + 1);
        let f = |n: usize| {
            let n = conv(n, 3, 2, 0)?;
            let n = conv(n, 3, 1, 0)?;
            let n = conv(n, 3, 2, 0)?; // max pool (the padded 3×3 keeps the size)
            let n = conv(n, 3, 1, 0)?;
            conv(n, 3, 2, 0).filter(|&m| m > 0)
        };
        Some((f(h)?, f(w)?))
    }

    /// # Shapes
    /// - `x`: `[batch, 3, h, w]` → `[batch, 288·w, h', w']` (35×35 for 299×299)
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let x = self.Conv2d_1a_3x3.forward(x);
        let x = self.Conv2d_2a_3x3.forward(x);
        let x = self.pool.forward(self.Conv2d_2b_3x3.forward(x));
        let x = self.Conv2d_3b_1x1.forward(x);
        let x = self.pool.forward(self.Conv2d_4a_3x3.forward(x));
        self.Mixed_5d
            .forward(self.Mixed_5c.forward(self.Mixed_5b.forward(x)))
    }
}

/// The TCN. Tensor names `trunk.<torchvision name>.*`, `head.{0,1}`, `softmax.*`, `fc`,
/// `embedding`.
#[derive(Module, Debug)]
pub struct Tcn {
    /// Inception-v3 up to Mixed_5d.
    pub trunk: InceptionTrunk,
    /// The two 3×3 convolutions (ReLU).
    pub head: Vec<Conv2d>,
    /// Spatial soft-argmax.
    pub softmax: SpatialSoftArgmax,
    /// Fully-connected layer (ReLU).
    pub fc: Linear,
    /// Embedding layer.
    pub embedding: Linear,
    #[module(skip)]
    input: [usize; 2],
    #[module(skip)]
    normalize: bool,
}

impl TcnConfig {
    /// Builds the TCN, or explains why the input is too small.
    pub fn init(&self, device: &Device) -> Result<Tcn, NetsError> {
        let w = self.width_multiplier;
        if !(w > 0.0 && w.is_finite()) {
            return Err(NetsError::Config("width_multiplier must be > 0".into()));
        }
        let small = || {
            NetsError::Config(format!(
                "a {}x{} image is too small for the TCN (Inception trunk and two 3x3 convs)",
                self.height, self.width
            ))
        };
        let (h, wd) = InceptionTrunk::output_size(self.height, self.width).ok_or_else(small)?;
        if h < 5 || wd < 5 {
            return Err(small());
        }
        let (trunk, c) = InceptionTrunk::new(w, device);
        let hc = scaled(self.head_channels, w);
        let fc = scaled(self.fc, w);
        Ok(Tcn {
            trunk,
            head: vec![
                Conv2dConfig::new([c, hc], [3, 3]).init(device),
                Conv2dConfig::new([hc, hc], [3, 3]).init(device),
            ],
            softmax: SpatialSoftArgmaxConfig::new()
                .with_learn_temperature(true)
                .init(device),
            fc: LinearConfig::new(2 * hc, fc).init(device),
            embedding: LinearConfig::new(fc, self.embedding).init(device),
            input: [self.height, self.width],
            normalize: self.normalize,
        })
    }
}

impl Tcn {
    /// Embeddings of an image batch, with the input's shape checked.
    ///
    /// # Shapes
    /// - `images`: `[batch, 3, height, width]`
    /// - output: `[batch, embedding]` (unit rows when `normalize`)
    pub fn forward(&self, images: Tensor<4>) -> Result<Tensor<2>, NetsError> {
        let [h, w] = self.input;
        expect_dims("image", &images, [None, Some(3), Some(h), Some(w)])?;
        let mut x = self.trunk.forward(images);
        for conv in &self.head {
            x = relu(conv.forward(x));
        }
        let e = self
            .embedding
            .forward(relu(self.fc.forward(self.softmax.forward(x))));
        Ok(if self.normalize {
            let n = e.clone().square().sum_dim(1).sqrt().clamp_min(1e-12);
            e.div(n)
        } else {
            e
        })
    }
}
