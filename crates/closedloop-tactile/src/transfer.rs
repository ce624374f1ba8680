//! The transfer set of the general regrasping policy (Sec. 4.5.3): for every failed grasp
//! of a training object's grasp set, the input is the grasp's features under a predictor
//! shared by all objects (20 principal components in the thesis) and the target is the
//! correction the object's own linear policy makes from its own 5 components. The
//! general policy learns to mimic all individual policies at once.

use crate::TactileError;
use crate::evaluate::RegraspPolicy;
use crate::features::GraspSequence;
use crate::general::{GeneralPolicy, GeneralPolicyConfig, LmHistory};
use crate::predictor::StabilityPredictor;
use closedloop_core::seed::rng_from_seed;
use rand::seq::SliceRandom;
use serde::Serialize;

/// Fewest pairs [`TransferSet::fit_general`] splits into training, validation and test.
pub const MIN_PAIRS: usize = 10;

/// The general policy fitted on a transfer set.
#[derive(Debug, Clone, Serialize)]
pub struct GeneralFit {
    /// The network (left out of serialised reports; it has its own file).
    #[serde(skip)]
    pub policy: GeneralPolicy,
    /// Levenberg–Marquardt's history.
    pub history: LmHistory,
    /// Test-split mean squared error per output (m², rad²).
    pub test_mse: f64,
    /// Train / validation / test pairs.
    pub split: [usize; 3],
}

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

    /// The general policy on a shuffled 70 / 15 / 15 split (shuffled with `cfg.seed`: the
    /// pairs come object by object), early-stopped on the validation part, with its test
    /// error; fewer than [`MIN_PAIRS`] pairs are refused.
    pub fn fit_general(&self, cfg: &GeneralPolicyConfig) -> Result<GeneralFit, TactileError> {
        let n = self.len();
        if n < MIN_PAIRS {
            return Err(TactileError::Config(format!(
                "the transfer set has {n} pairs; at least {MIN_PAIRS} are needed to split it"
            )));
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.shuffle(&mut rng_from_seed(cfg.seed));
        let (n_train, n_val) = ((n * 70) / 100, ((n * 15) / 100).max(1));
        let pick = |idx: &[usize], from: &[Vec<f64>]| {
            idx.iter().map(|&i| from[i].clone()).collect::<Vec<_>>()
        };
        let (tr, rest) = order.split_at(n_train);
        let (va, te) = rest.split_at(n_val);
        let (policy, history) = GeneralPolicy::fit(
            (&pick(tr, &self.inputs), &pick(tr, &self.targets)),
            (&pick(va, &self.inputs), &pick(va, &self.targets)),
            cfg,
        )?;
        let mut se = 0.0;
        for &i in te {
            let y = policy.act(&self.inputs[i])?;
            se += y
                .iter()
                .zip(&self.targets[i])
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>();
        }
        let outputs = self.targets.first().map_or(1, Vec::len);
        Ok(GeneralFit {
            policy,
            history,
            test_mse: se / (te.len() * outputs).max(1) as f64,
            split: [tr.len(), va.len(), te.len()],
        })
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
