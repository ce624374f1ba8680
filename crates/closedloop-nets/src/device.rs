//! Backend selection at run time. Burn 0.22's tensors carry their backend in the `Device`,
//! so the rest of the crate is backend-free; this module only maps a name to a device.
//!
//! `flex` (Burn's pure-Rust CPU backend) is always compiled in and is the default. `ndarray`
//! and `wgpu` exist when the crate features of the same name are enabled.

use crate::NetsError;
use burn::tensor::Device;
use serde::{Deserialize, Serialize};

/// A tensor backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// Burn's pure-Rust CPU backend (default).
    #[default]
    Flex,
    /// The older ndarray CPU backend (crate feature `ndarray`; deprecated upstream).
    Ndarray,
    /// WebGPU/Vulkan through CubeCL (crate feature `wgpu`).
    Wgpu,
}

impl Backend {
    /// Parses `flex`, `ndarray` or `wgpu`.
    pub fn parse(name: &str) -> Result<Self, NetsError> {
        match name {
            "flex" | "cpu" => Ok(Self::Flex),
            "ndarray" => Ok(Self::Ndarray),
            "wgpu" | "gpu" => Ok(Self::Wgpu),
            other => Err(NetsError::Backend(
                other.to_string(),
                "expected one of flex, ndarray, wgpu".into(),
            )),
        }
    }

    /// The inference device of this backend.
    pub fn device(self) -> Result<Device, NetsError> {
        match self {
            Self::Flex => Ok(Device::flex()),
            #[cfg(feature = "ndarray")]
            #[allow(deprecated)]
            Self::Ndarray => Ok(Device::ndarray()),
            #[cfg(feature = "wgpu")]
            Self::Wgpu => Ok(Device::wgpu(Default::default())),
            #[allow(unreachable_patterns)]
            other => Err(NetsError::Backend(
                format!("{other:?}").to_lowercase(),
                "not compiled in; rebuild with the cargo feature of that name".into(),
            )),
        }
    }

    /// The training device: the same backend wrapped in autodiff.
    pub fn train_device(self) -> Result<Device, NetsError> {
        Ok(self.device()?.autodiff())
    }
}

static SEED_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs `init` right after seeding `device`'s generator, holding a process-wide lock so that
/// concurrent initialisations (parallel tests, several learners) cannot interleave their
/// draws: the same seed then always gives the same parameters on the same backend.
pub fn seeded<T>(device: &Device, seed: u64, init: impl FnOnce() -> T) -> T {
    let _guard = SEED_LOCK
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    device.seed(seed);
    init()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_and_rejects_others() {
        assert_eq!(Backend::parse("flex").ok(), Some(Backend::Flex));
        assert_eq!(Backend::parse("wgpu").ok(), Some(Backend::Wgpu));
        assert!(Backend::parse("tpu").is_err());
        assert!(Backend::Flex.device().is_ok());
    }
}
