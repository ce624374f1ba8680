//! The frozen conv trunk of the visuomotor net (thesis Fig. 2.2, Sec. 2.4.4): after pose
//! pre-training its weights are fixed, so the feature points of an image are a fixed
//! function of it. This module turns camera frames into those points and loads a trunk from
//! a `train pose` checkpoint, refusing one of another architecture.
//!
//! It does not train anything; the policy head lives in [`crate::policy`].

use crate::VisuomotorError;
use burn::tensor::Device;
use closedloop_data::Checkpoint;
use closedloop_nets::convert::{tensor, values};
use closedloop_nets::device::try_seeded;
use closedloop_nets::{NamedTensors, VisuomotorConfig, VisuomotorNet, load_named, named_tensors};
use closedloop_sim::CameraImage;
use std::path::Path;

/// Tensor-name prefixes of the trunk (everything before the pose and torque heads).
pub const TRUNK_PREFIXES: [&str; 5] = ["conv1.", "stages.", "taps.", "points_conv.", "softmax."];

/// Whether a checkpoint tensor belongs to the trunk.
pub fn is_trunk(name: &str) -> bool {
    TRUNK_PREFIXES.iter().any(|p| name.starts_with(p))
}

/// A conv trunk for inference on the CPU backend.
#[derive(Debug, Clone)]
pub struct FrozenTrunk {
    net: VisuomotorNet,
    config: VisuomotorConfig,
}

impl FrozenTrunk {
    /// A randomly initialised trunk (the "untrained" baseline, and tests).
    pub fn random(config: &VisuomotorConfig, seed: u64) -> Result<Self, VisuomotorError> {
        let device = Device::flex();
        let net = try_seeded(&device, seed, || config.init(&device))?;
        Ok(Self {
            net,
            config: config.clone(),
        })
    }

    /// A trunk from named tensors (e.g. a pose trainer's, in process): the trunk tensors
    /// are taken, the heads are `config`'s fresh ones.
    pub fn from_tensors(
        config: &VisuomotorConfig,
        tensors: &NamedTensors,
    ) -> Result<Self, VisuomotorError> {
        let device = Device::flex();
        let fresh = try_seeded(&device, 0, || config.init(&device))?;
        let trunk: NamedTensors = tensors
            .iter()
            .filter(|(n, _)| is_trunk(n))
            .map(|(n, t)| (n.clone(), t.clone()))
            .collect();
        Ok(Self {
            net: with_trunk(fresh, &trunk)?,
            config: config.clone(),
        })
    }

    /// The architecture stored in a `train pose` checkpoint, with the policy head resized
    /// to `state_dim` inputs and `action_dim` outputs.
    pub fn checkpoint_config(
        dir: &Path,
        state_dim: usize,
        action_dim: usize,
    ) -> Result<VisuomotorConfig, VisuomotorError> {
        let c = architecture(dir, &Checkpoint::load_config(dir)?)?;
        Ok(c.with_state_dim(state_dim).with_action_dim(action_dim))
    }

    /// The trunk of a `train pose` checkpoint (kind `visuomotor`). `config` fixes the heads
    /// the caller wants (robot-state width, actions); the checkpoint's architecture must
    /// agree with it on everything the trunk depends on (image size, stages, channels), and
    /// every trunk tensor must be present with the expected shape.
    pub fn load(dir: &Path, config: &VisuomotorConfig) -> Result<Self, VisuomotorError> {
        let ck = Checkpoint::load(dir)?;
        if ck.config.get("kind").and_then(|k| k.as_str()) != Some("visuomotor") {
            return Err(VisuomotorError::Mismatch(format!(
                "{}: not a visuomotor checkpoint (kind {:?})",
                dir.display(),
                ck.config.get("kind")
            )));
        }
        let theirs = architecture(dir, &ck.config)?;
        let key = |c: &VisuomotorConfig| {
            (
                c.height,
                c.width,
                c.stages,
                c.channels,
                c.conv1_channels,
                c.stage_channels,
                c.feature_maps,
            )
        };
        if key(&theirs) != key(config) {
            return Err(VisuomotorError::Mismatch(format!(
                "{}: the trunk is for {}x{} images, {} stages, {}/{} channels, {} feature maps; \
                 this run needs {}x{}, {} stages, {}/{} channels, {} feature maps",
                dir.display(),
                theirs.width,
                theirs.height,
                theirs.stages,
                theirs.conv1_channels,
                theirs.stage_channels,
                theirs.feature_maps,
                config.width,
                config.height,
                config.stages,
                config.conv1_channels,
                config.stage_channels,
                config.feature_maps
            )));
        }
        Self::from_tensors(config, &ck.tensors)
            .map_err(|e| VisuomotorError::Mismatch(format!("{}: {e}", dir.display())))
    }

    /// The network config (heads included).
    pub fn config(&self) -> &VisuomotorConfig {
        &self.config
    }

    /// The whole net (trunk + freshly initialised heads).
    pub fn net(&self) -> &VisuomotorNet {
        &self.net
    }

    /// Number of feature-point coordinates per image.
    pub fn points(&self) -> usize {
        self.config.feature_points()
    }

    /// Feature points of a batch of frames, `(x, y)` per map in [-1, 1].
    ///
    /// # Shapes
    /// - `frames`: `n` images of the configured width × height
    /// - output: `n` rows of `2 * feature_maps`
    pub fn features(&self, frames: &[&CameraImage]) -> Result<Vec<Vec<f64>>, VisuomotorError> {
        let (h, w) = (self.config.height, self.config.width);
        for f in frames {
            if (f.height, f.width) != (h, w) {
                return Err(VisuomotorError::Mismatch(format!(
                    "frame is {}x{}, the trunk takes {w}x{h}",
                    f.width, f.height
                )));
            }
        }
        let flat: Vec<f32> = frames.iter().flat_map(|f| chw(&f.rgb, h, w)).collect();
        let x = tensor(flat, [frames.len(), 3, h, w], &Device::flex())?;
        let p = values(self.net.feature_points(x))?;
        let d = self.points();
        Ok(p.chunks(d)
            .map(|r| r.iter().map(|&v| f64::from(v)).collect())
            .collect())
    }
}

/// The `architecture` entry of a checkpoint's config.json.
fn architecture(
    dir: &Path,
    config: &serde_json::Value,
) -> Result<VisuomotorConfig, VisuomotorError> {
    let arch = config.get("architecture").ok_or_else(|| {
        VisuomotorError::Mismatch(format!("{}: no architecture in config.json", dir.display()))
    })?;
    serde_json::from_value(arch.clone())
        .map_err(|e| VisuomotorError::Mismatch(format!("{}: architecture: {e}", dir.display())))
}

/// Interleaved RGB bytes → channel-first floats in [0, 1] (what `train pose` feeds the net).
pub fn chw(rgb: &[u8], h: usize, w: usize) -> Vec<f32> {
    let mut out = vec![0.0f32; 3 * h * w];
    for (k, px) in rgb.chunks_exact(3).enumerate().take(h * w) {
        for c in 0..3 {
            out[c * h * w + k] = f32::from(px[c]) / 255.0;
        }
    }
    out
}

/// `net` with its trunk tensors replaced by `trunk` (strict on the trunk: every trunk tensor
/// of `net` must be in `trunk` with its shape, and `trunk` may hold nothing else).
pub fn with_trunk(
    net: VisuomotorNet,
    trunk: &NamedTensors,
) -> Result<VisuomotorNet, VisuomotorError> {
    let mut all = named_tensors(&net)?;
    let missing: Vec<&String> = all
        .keys()
        .filter(|n| is_trunk(n) && !trunk.contains_key(*n))
        .collect();
    if !missing.is_empty() {
        return Err(VisuomotorError::Mismatch(format!(
            "the trunk lacks {missing:?}"
        )));
    }
    for (name, t) in trunk {
        if !is_trunk(name) {
            return Err(VisuomotorError::Mismatch(format!(
                "'{name}' is not a trunk tensor"
            )));
        }
        all.insert(name.clone(), t.clone());
    }
    Ok(load_named(net, &all)?)
}
