//! The grasp-stability predictor of Sec. 4.5.1 as one trained artefact: the feature
//! extractor (its learned dictionary included) and the linear SVM on its descriptors,
//! plus the components the regrasp policies read (Sec. 4.4.1: the leading principal
//! components of the same descriptors, or of their non-tactile part — `policy_input`).
//! Saved and loaded as one JSON file.

use crate::TactileError;
use crate::features::{GraspFeatureConfig, GraspFeatures, GraspSequence};
use crate::policy_input::{PolicyInputConfig, PolicyInputs};
use crate::svm::{LinearSvm, SvmConfig};
use serde::{Deserialize, Serialize};

/// A trained predictor.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StabilityPredictor {
    /// The object it was trained on (a name; `all` for a combined one).
    pub object: String,
    /// Descriptor extraction.
    pub features: GraspFeatures,
    /// Stable (true) vs. failing grasps.
    pub svm: LinearSvm,
    /// The regrasp policies' inputs.
    pub inputs: PolicyInputs,
}

/// What the predictor sees of one grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// The descriptor.
    pub descriptor: Vec<f64>,
    /// The SVM's decision value (positive: stable).
    pub decision: f64,
    /// The regrasp policies' inputs: leading principal components, each in units of its
    /// standard deviation over the training grasps.
    pub components: Vec<f64>,
}

impl StabilityPredictor {
    /// Learns the dictionary on `grasps`, describes them, then as
    /// [`StabilityPredictor::with_features`].
    pub fn train(
        object: &str,
        grasps: &[&GraspSequence],
        held: &[bool],
        features: &GraspFeatureConfig,
        svm: &SvmConfig,
        inputs: &PolicyInputConfig,
    ) -> Result<Self, TactileError> {
        let features = GraspFeatures::learn(grasps, features)?;
        let x = features.describe_all(grasps)?;
        Self::with_features(object, features, &x, held, svm, inputs)
    }

    /// Fits the SVM on the `descriptors` (made by `features`) and their outcomes `held`,
    /// and the policies' `inputs`.
    pub fn with_features(
        object: &str,
        features: GraspFeatures,
        descriptors: &[Vec<f64>],
        held: &[bool],
        svm: &SvmConfig,
        inputs: &PolicyInputConfig,
    ) -> Result<Self, TactileError> {
        if descriptors.len() != held.len() {
            return Err(TactileError::Shape(format!(
                "{} grasps but {} outcomes",
                descriptors.len(),
                held.len()
            )));
        }
        Ok(Self {
            object: object.into(),
            svm: LinearSvm::fit(descriptors, held, svm)?,
            inputs: PolicyInputs::fit(descriptors, features.state_len(), inputs)?,
            features,
        })
    }

    /// Describes, classifies and projects one grasp.
    pub fn assess(&self, grasp: &GraspSequence) -> Result<Assessment, TactileError> {
        let descriptor = self.features.describe(grasp)?;
        Ok(Assessment {
            decision: self.svm.decision(&descriptor)?,
            components: self.inputs.components(&descriptor)?,
            descriptor,
        })
    }
}
