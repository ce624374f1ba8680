//! Inception-v3 building blocks with torchvision's structure and parameter names:
//! `BasicConv2d` = conv (no bias) → batch norm (ε = 1e-3) → ReLU, and `InceptionA` with its
//! 1×1, 5×5, double-3×3 and average-pool branches concatenated along channels.

use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::pool::{AvgPool2d, AvgPool2dConfig};
use burn::nn::{BatchNorm, BatchNormConfig, PaddingConfig2d};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};

/// Conv → BN → ReLU. Tensor names `conv.weight`, `bn.gamma|beta|running_mean|running_var`
/// (exported as torchvision's `bn.weight|bias|running_mean|running_var`).
#[derive(Module, Debug)]
pub struct BasicConv2d {
    /// Convolution without bias.
    pub conv: Conv2d,
    /// Batch normalisation.
    pub bn: BatchNorm,
    /// Normalise each image by its own per-channel statistics instead of the batch's
    /// (see [`super::Tcn::with_instance_norm`]).
    #[module(skip)]
    pub(crate) instance_norm: bool,
}

impl BasicConv2d {
    /// `inp → out` channels, square `kernel`, `stride`, symmetric `pad`.
    pub fn new(
        inp: usize,
        out: usize,
        kernel: usize,
        stride: usize,
        pad: usize,
        device: &Device,
    ) -> Self {
        Self {
            conv: Conv2dConfig::new([inp, out], [kernel, kernel])
                .with_stride([stride, stride])
                .with_padding(PaddingConfig2d::Explicit(pad, pad, pad, pad))
                .with_bias(false)
                .init(device),
            bn: BatchNormConfig::new(out).with_epsilon(1e-3).init(device),
            instance_norm: false,
        }
    }

    /// # Shapes
    /// - `x`: `[batch, in, h, w]` → `[batch, out, h', w']`
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let x = self.conv.forward(x);
        if self.instance_norm {
            relu(instance_norm(x, &self.bn))
        } else {
            relu(self.bn.forward(x))
        }
    }
}

/// `bn`'s affine map on `x` normalised per (image, channel) over its pixels: what batch
/// norm in training mode computes for a batch of one image, for every image of the
/// batch at once and on any device.
///
/// # Shapes
/// - `x`: `[batch, channels, h, w]` → same
fn instance_norm(x: Tensor<4>, bn: &BatchNorm) -> Tensor<4> {
    let [n, c, h, w] = x.dims();
    let flat = x.reshape([n, c, h * w]);
    let centred = flat.clone() - flat.mean_dim(2);
    let var = centred.clone().powi_scalar(2).mean_dim(2);
    let y = (centred / var.add_scalar(bn.epsilon).sqrt()).reshape([n, c, h, w]);
    y * bn.gamma.val().reshape([1, c, 1, 1]) + bn.beta.val().reshape([1, c, 1, 1])
}

/// torchvision's `InceptionA(in_channels, pool_features)`, every width scaled by the
/// multiplier applied by the caller.
#[derive(Module, Debug)]
pub struct InceptionA {
    /// 1×1 branch.
    pub branch1x1: BasicConv2d,
    /// 1×1 → 5×5 branch.
    pub branch5x5_1: BasicConv2d,
    /// Second conv of the 5×5 branch.
    pub branch5x5_2: BasicConv2d,
    /// 1×1 → 3×3 → 3×3 branch.
    pub branch3x3dbl_1: BasicConv2d,
    /// Second conv of the double-3×3 branch.
    pub branch3x3dbl_2: BasicConv2d,
    /// Third conv of the double-3×3 branch.
    pub branch3x3dbl_3: BasicConv2d,
    /// 1×1 conv after the 3×3 average pool.
    pub branch_pool: BasicConv2d,
    #[module(skip)]
    pool: AvgPool2d,
}

/// Channel widths of an `InceptionA` block at width multiplier `w`: (1×1, 5×5 reduce, 5×5,
/// 3×3dbl reduce, 3×3dbl, pool).
pub fn inception_a_widths(pool_features: usize, w: f64) -> [usize; 6] {
    [64, 48, 64, 64, 96, pool_features].map(|c| scaled(c, w))
}

/// `c × w`, rounded, at least 1.
pub fn scaled(c: usize, w: f64) -> usize {
    ((c as f64 * w).round() as usize).max(1)
}

impl InceptionA {
    /// A block on `inp` channels with `pool_features` pool-branch channels at width `w`.
    pub fn new(inp: usize, pool_features: usize, w: f64, device: &Device) -> Self {
        let [c1, c5r, c5, c3r, c3, cp] = inception_a_widths(pool_features, w);
        Self {
            branch1x1: BasicConv2d::new(inp, c1, 1, 1, 0, device),
            branch5x5_1: BasicConv2d::new(inp, c5r, 1, 1, 0, device),
            branch5x5_2: BasicConv2d::new(c5r, c5, 5, 1, 2, device),
            branch3x3dbl_1: BasicConv2d::new(inp, c3r, 1, 1, 0, device),
            branch3x3dbl_2: BasicConv2d::new(c3r, c3, 3, 1, 1, device),
            branch3x3dbl_3: BasicConv2d::new(c3, c3, 3, 1, 1, device),
            branch_pool: BasicConv2d::new(inp, cp, 1, 1, 0, device),
            pool: AvgPool2dConfig::new([3, 3])
                .with_strides([1, 1])
                .with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1))
                .init(),
        }
    }

    /// Output channels of the block.
    pub fn out_channels(pool_features: usize, w: f64) -> usize {
        let [c1, _, c5, _, c3, cp] = inception_a_widths(pool_features, w);
        c1 + c5 + c3 + cp
    }

    /// # Shapes
    /// - `x`: `[batch, in, h, w]` → `[batch, out_channels, h, w]`
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let b1 = self.branch1x1.forward(x.clone());
        let b5 = self
            .branch5x5_2
            .forward(self.branch5x5_1.forward(x.clone()));
        let b3 = self.branch3x3dbl_3.forward(
            self.branch3x3dbl_2
                .forward(self.branch3x3dbl_1.forward(x.clone())),
        );
        let bp = self.branch_pool.forward(self.pool.forward(x));
        Tensor::cat(vec![b1, b5, b3, bp], 1)
    }
}
