//! The global policy's linearisation on the linear-quadratic problem of [`crate::lq_tests`]:
//! global sampling's regression targets with a steep policy, by linearisation.

use crate::Condition;
use crate::lq_tests::{LinearEnv, T, cost};
use crate::trainer::{Algo, TrainConfig, Trainer};
use nalgebra::{DMatrix, DVector};

/// A bounded global policy with steep slopes, u = sin(100 p): its Jacobian at a step's mean
/// state says nothing about its values a few centimetres away. It records its targets.
struct Kinked {
    cov: DMatrix<f64>,
    targets: Vec<f64>,
}

impl crate::policy::GlobalPolicy for Kinked {
    fn dx(&self) -> usize {
        2
    }
    fn du(&self) -> usize {
        1
    }
    fn mean(&self, x: &[f64]) -> Vec<f64> {
        vec![(100.0 * x[0]).sin()]
    }
    fn covariance(&self) -> &DMatrix<f64> {
        &self.cov
    }
    fn set_covariance(&mut self, cov: DMatrix<f64>) {
        self.cov = cov;
    }
    fn fit(&mut self, _: &[DVector<f64>], y: &[DVector<f64>], _: &[f64], _: u64) -> f64 {
        self.targets = y.iter().map(|v| v[0]).collect();
        0.0
    }
}

/// Global sampling regresses π onto the new local means at every sampled state; with the
/// Jacobian at the mean state a steep π is extrapolated far past its ±1 range; with the
/// regression on the sampled states (the default) the targets stay near it.
#[test]
fn global_sampling_targets_follow_the_configured_linearisation() {
    use crate::trainer::{Linearization, Scheme};
    let largest = |lin: Linearization| {
        let cfg = TrainConfig {
            algo: Algo::Pi2,
            scheme: Scheme::GlobalSampling,
            samples: 10,
            init_variance: 1.0,
            policy_linearization: lin,
            seed: 5,
            ..TrainConfig::default()
        };
        let mut tr = Trainer::new(cfg, vec![Condition::from_seed(0)], T, 2, &[0.0]).expect("ok");
        let mut envs = vec![LinearEnv::new(), LinearEnv::new()];
        let mut pi = Kinked {
            cov: DMatrix::identity(1, 1),
            targets: Vec::new(),
        };
        tr.iterate(&mut envs, &cost(), Some(&mut pi))
            .expect("iteration");
        pi.targets.iter().fold(0.0f64, |m, y| m.max(y.abs()))
    };
    let (regression, jacobian) = (
        largest(Linearization::Regression),
        largest(Linearization::Jacobian),
    );
    assert!(regression < 5.0, "regression targets reach {regression}");
    assert!(
        jacobian > 4.0 * regression,
        "jacobian {jacobian} vs regression {regression}"
    );
}
