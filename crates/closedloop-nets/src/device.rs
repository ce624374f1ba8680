//! Backend selection at run time. Burn 0.22's tensors carry their backend in the `Device`,
//! so the rest of the crate is backend-free; this module only maps a name to a device.
//!
//! `flex` (Burn's pure-Rust CPU backend) is always compiled in and is the default. `ndarray`
//! and `wgpu` exist when the crate features of the same name are enabled.

use crate::NetsError;
use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Bool, Device, Int, Tensor};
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

/// Runs `draw` right after seeding `device`'s generator, holding a process-wide lock so
/// that concurrent draws (parallel tests, several learners on worker threads) cannot
/// interleave: the same seed then always gives the same tensors on the same backend.
/// `draw` must draw eagerly (`Tensor::random`); for modules use [`seeded`], because Burn
/// initialises a module's parameters lazily, at their first use.
pub fn seeded_draws<T>(device: &Device, seed: u64, draw: impl FnOnce() -> T) -> T {
    let _guard = SEED_LOCK
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    device.seed(seed);
    draw()
}

/// A module built by `init` whose parameters are all drawn, under the lock of
/// [`seeded_draws`], from `device`'s generator seeded with `seed`. Burn's initialisers are
/// lazy: without forcing them here the draws would happen at the first forward pass, from
/// whatever state the shared generator then has, so the seed would not fix the
/// parameters and parallel runs would not be reproducible.
pub fn seeded<M: Module>(device: &Device, seed: u64, init: impl FnOnce() -> M) -> M {
    seeded_draws(device, seed, || materialised(init()))
}

/// [`seeded`] for a fallible `init`.
pub fn try_seeded<M: Module, E>(
    device: &Device,
    seed: u64,
    init: impl FnOnce() -> Result<M, E>,
) -> Result<M, E> {
    seeded_draws(device, seed, || init().map(materialised))
}

/// `module` with every lazily initialised parameter drawn now.
fn materialised<M: Module>(module: M) -> M {
    struct Draw;
    impl ModuleVisitor for Draw {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            let _ = param.val();
        }
        fn visit_int<const D: usize>(&mut self, param: &Param<Tensor<D, Int>>) {
            let _ = param.val();
        }
        fn visit_bool<const D: usize>(&mut self, param: &Param<Tensor<D, Bool>>) {
            let _ = param.val();
        }
    }
    module.visit(&mut Draw);
    module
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
