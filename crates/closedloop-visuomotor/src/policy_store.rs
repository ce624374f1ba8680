//! The stored form of a [`VisionPolicy`] (run state, resume): architecture, training
//! settings, input map, Σ_π, the head's scalings and the whole net's parameters as f32 bit
//! patterns.

use crate::policy::{HeadTrainConfig, PolicyInputs, VisionPolicy};
use crate::scaling::HeadScaling;
use closedloop_nets::{NamedTensors, VisuomotorConfig};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The serialised form.
#[derive(Serialize, Deserialize)]
struct Stored {
    config: VisuomotorConfig,
    train: HeadTrainConfig,
    inputs: PolicyInputs,
    dx: usize,
    cov: DMatrix<f64>,
    /// Parameters as f32 bit patterns: a decimal round trip through JSON can move an f32 by
    /// one ulp (parsed as f64, then rounded), and a resumed run must continue exactly.
    tensors: std::collections::BTreeMap<String, (Vec<usize>, Vec<u32>)>,
    #[serde(default)]
    scaling: Option<HeadScaling>,
}

impl Serialize for VisionPolicy {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Stored {
            config: self.config.clone(),
            train: self.train.clone(),
            inputs: self.inputs.clone(),
            dx: self.dx,
            cov: self.cov.clone(),
            tensors: self
                .named_tensors()
                .map_err(serde::ser::Error::custom)?
                .into_iter()
                .map(|(n, (shape, v))| (n, (shape, v.iter().map(|x| x.to_bits()).collect())))
                .collect(),
            scaling: self.scaling.clone(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for VisionPolicy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let st = Stored::deserialize(d)?;
        let tensors: NamedTensors = st
            .tensors
            .into_iter()
            .map(|(n, (shape, v))| (n, (shape, v.into_iter().map(f32::from_bits).collect())))
            .collect();
        let mut p = Self::from_tensors(st.config, st.train, st.inputs, st.dx, st.cov, &tensors)
            .map_err(serde::de::Error::custom)?;
        p.scaling = st.scaling;
        Ok(p)
    }
}
