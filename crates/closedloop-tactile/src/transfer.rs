//! The transfer set of the general regrasping policy (Sec. 4.5.3): for every failed grasp
//! of a training object's grasp set, the input is the grasp's features under a predictor
//! shared by all objects (20 principal components in the thesis) and the target is the
//! correction the object's own linear policy makes from its own 5 components. The
//! general policy learns to mimic all individual policies at once.

use crate::TactileError;
use crate::evaluate::RegraspPolicy;
use crate::features::GraspSequence;
use crate::predictor::StabilityPredictor;
use serde::Serialize;

/// Input-target pairs for the general policy.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TransferSet {
    /// Shared-PCA features of the failed grasps.
    pub inputs: Vec<Vec<f64>>,
    /// The individual policy's correction of each.
    pub targets: Vec<Vec<f64>>,
}

impl TransferSet {
    /// Appends `other`.
    pub fn extend(&mut self, other: TransferSet) {
        self.inputs.extend(other.inputs);
        self.targets.extend(other.targets);
    }

    /// Pairs.
    pub fn len(&self) -> usize {
        self.inputs.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }
}

/// The pairs of `failed` grasps of one object, whose policy `policy` reads `own`'s
/// components, described for the general policy by `shared`.
pub fn transfer_set(
    failed: &[&GraspSequence],
    own: &StabilityPredictor,
    policy: &dyn RegraspPolicy,
    shared: &StabilityPredictor,
) -> Result<TransferSet, TactileError> {
    let mut set = TransferSet::default();
    for g in failed {
        let target = policy.adjust(&own.assess(g)?.components)?;
        set.inputs.push(shared.assess(g)?.components);
        set.targets.push(target.to_vec());
    }
    Ok(set)
}
