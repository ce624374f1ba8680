//! Config of the visuomotor net and the spatial sizes it implies.
//!
//! Layout (thesis Fig. 2.2, all convolutions unpadded, ReLU after each):
//! - `conv1`: 3×3, stride 2, `conv1_channels` (16) maps;
//! - `stages[k]`: (2×2 max-pool, except before the first) then 3×3 conv, `stage_channels`
//!   (32) maps — five stages in the thesis;
//! - `taps[k]`: 1×1 conv of stage k's output, nearest-neighbour upscaled to stage 0's
//!   resolution (125×157 for a 256×320 image, as in the caption) and summed;
//! - `points_conv`: final 1×1 conv to `feature_maps` (32) maps → spatial soft-argmax →
//!   2 × 32 = 64 feature points;
//! - `pose_head`: feature points → `pose_dim` (18 = three 3-D points on each of two objects);
//! - `policy`: [current points, first-image points, robot state (33)] → 40 → 40 → 7 torques.

use crate::NetsError;
use burn::config::Config;

/// Config of [`super::VisuomotorNet`]; [`VisuomotorConfig::thesis`] and
/// [`VisuomotorConfig::small`] are the two presets.
#[derive(Config, Debug)]
pub struct VisuomotorConfig {
    /// Image height in pixels.
    pub height: usize,
    /// Image width in pixels.
    pub width: usize,
    /// Number of 3×3 conv stages after the stride-2 conv.
    pub stages: usize,
    /// Image channels.
    #[config(default = 3)]
    pub channels: usize,
    /// Maps of the stride-2 conv.
    #[config(default = 16)]
    pub conv1_channels: usize,
    /// Maps of each stage (and of each 1×1 tap).
    #[config(default = 32)]
    pub stage_channels: usize,
    /// Maps fed to the spatial soft-argmax (feature points = 2 × this).
    #[config(default = 32)]
    pub feature_maps: usize,
    /// Robot-state input of the policy head.
    #[config(default = 33)]
    pub state_dim: usize,
    /// Hidden widths of the policy head.
    #[config(default = "vec![40, 40]")]
    pub hidden: Vec<usize>,
    /// Torque outputs.
    #[config(default = 7)]
    pub action_dim: usize,
    /// Pose-regression outputs of the pre-training head.
    #[config(default = 18)]
    pub pose_dim: usize,
    /// Whether the soft-argmax temperature is learned.
    #[config(default = true)]
    pub learn_temperature: bool,
    /// The soft-argmax temperature (its initial value when learned). 0.1 because the maps
    /// of [0, 1] images start with a contrast of a few tenths: at 1.0 the softmax over the
    /// 125×157 (or 29×37) positions is nearly uniform and pose training stalls (measured:
    /// no progress in 15 epochs on the bright-patch test, versus 5× lower error at 0.1).
    #[config(default = 0.1)]
    pub softmax_temperature: f64,
}

/// Spatial sizes `(height, width)` through the trunk.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StageSizes {
    /// After the stride-2 conv.
    pub conv1: (usize, usize),
    /// After each stage's conv (stage 0 is the skip-connection resolution).
    pub stages: Vec<(usize, usize)>,
}

impl VisuomotorConfig {
    /// The thesis' network: 256×320 RGB, five stages.
    pub fn thesis() -> Self {
        Self::new(256, 320, 5)
    }

    /// A CPU-sized network: 64×80 RGB, three stages (five do not fit 64×80 unpadded).
    pub fn small() -> Self {
        Self::new(64, 80, 3)
    }

    /// Feature points per image (2 × `feature_maps`).
    pub fn feature_points(&self) -> usize {
        2 * self.feature_maps
    }

    /// Input width of the policy head.
    pub fn policy_input(&self) -> usize {
        2 * self.feature_points() + self.state_dim
    }

    /// The spatial sizes, or an error when the image is too small for the stages.
    pub fn sizes(&self) -> Result<StageSizes, NetsError> {
        let too_small = |at: &str| {
            NetsError::Config(format!(
                "a {}x{} image is too small for {} stages: nothing is left at {at}",
                self.height, self.width, self.stages
            ))
        };
        if self.stages == 0 || self.channels == 0 {
            return Err(NetsError::Config("stages and channels must be ≥ 1".into()));
        }
        let conv = |n: usize| n.checked_sub(3).map(|m| m + 1).filter(|&m| m > 0);
        let conv1 = (
            self.height
                .checked_sub(3)
                .map(|m| m / 2 + 1)
                .ok_or_else(|| too_small("conv1"))?,
            self.width
                .checked_sub(3)
                .map(|m| m / 2 + 1)
                .ok_or_else(|| too_small("conv1"))?,
        );
        let mut stages = Vec::with_capacity(self.stages);
        let mut cur = conv1;
        for k in 0..self.stages {
            if k > 0 {
                cur = (cur.0 / 2, cur.1 / 2);
            }
            let at = format!("stage {k}");
            cur = (
                conv(cur.0).ok_or_else(|| too_small(&at))?,
                conv(cur.1).ok_or_else(|| too_small(&at))?,
            );
            stages.push(cur);
        }
        Ok(StageSizes { conv1, stages })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_preset_reaches_the_captions_125_by_157() {
        let s = VisuomotorConfig::thesis().sizes().expect("sizes");
        assert_eq!(s.conv1, (127, 159));
        assert_eq!(s.stages[0], (125, 157));
        assert_eq!(s.stages.len(), 5);
        assert_eq!(s.stages[4], (4, 6));
        assert_eq!(VisuomotorConfig::thesis().policy_input(), 64 + 64 + 33);
    }

    #[test]
    fn too_small_images_are_a_config_error() {
        let e = VisuomotorConfig::new(64, 80, 5).sizes();
        assert!(matches!(e, Err(NetsError::Config(_))));
        assert!(VisuomotorConfig::small().sizes().is_ok());
    }
}
