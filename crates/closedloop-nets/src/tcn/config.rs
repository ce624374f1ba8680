//! Config of the TCN.

use burn::config::Config;

/// Config of [`super::Tcn`]. [`TcnConfig::thesis`] is the paper's size (299×299 input,
/// full-width Inception); [`TcnConfig::small`] a CPU-sized one.
#[derive(Config, Debug)]
pub struct TcnConfig {
    /// Image height.
    pub height: usize,
    /// Image width.
    pub width: usize,
    /// Width multiplier of every layer (1.0: torchvision's Inception-v3 widths, the only
    /// value with which ImageNet weights can be loaded).
    #[config(default = 1.0)]
    pub width_multiplier: f64,
    /// Channels of the two 3×3 convolutions after Mixed_5d (before the multiplier).
    #[config(default = 512)]
    pub head_channels: usize,
    /// Width of the fully-connected layer after the soft-argmax (before the multiplier).
    #[config(default = 2048)]
    pub fc: usize,
    /// Embedding size.
    #[config(default = 32)]
    pub embedding: usize,
    /// L2-normalise the embedding.
    #[config(default = false)]
    pub normalize: bool,
}

impl TcnConfig {
    /// 299×299, full width.
    pub fn thesis() -> Self {
        Self::new(299, 299)
    }

    /// 128×128 at width 0.25.
    pub fn small() -> Self {
        Self::new(128, 128).with_width_multiplier(0.25)
    }
}
