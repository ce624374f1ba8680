//! Self-supervised regrasping by policy search (thesis Sec. 4.4.1–4.4.2, 4.5.2): a linear
//! map from n tactile features φ (the leading principal components of the failed grasp's
//! ST-HMP descriptor) to the 6-D grasp adjustment (Δx, Δy, Δz, Δroll, Δpitch, Δyaw),
//! Δ = W φ, whose 6n weights θ = (w_x,1 … w_x,n, …, w_yaw,n) are searched by episodic REPS
//! over a Gaussian N(μ, Σ) (`closedloop_traj::reps`).
//!
//! One update collects `samples_per_update` regrasps: a random grasp is made; if the
//! stability predictor expects it to hold nothing is learned from it; otherwise up to
//! `max_regrasps` regrasps follow, each with a fresh θ ~ N(μ, Σ) applied to the latest
//! grasp's features, until one is predicted stable and survives the shake. Each regrasp is
//! one sample with the thesis' reward: 0 predicted to fail, 0.5 predicted stable but
//! dropped in the shake, 1 held.
//!
//! The world (the simulated hand and its predictor) is behind [`GraspWorld`]; this module
//! does not simulate anything. Not here: the general policy (`general`), the features.

use crate::TactileError;
use closedloop_core::seed::rng_from_seed;
use closedloop_traj::reps::{GaussianSearch, RepsConfig};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Grasp-adjustment dimensions: position (m) then roll, pitch, yaw (rad).
pub const ADJUSTMENT_DIMS: usize = 6;

/// One grasp as the learner sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// The policy's input features (n values).
    pub features: Vec<f64>,
    /// Whether the stability predictor expects the grasp to hold.
    pub predicted_stable: bool,
}

/// The robot, its objects and its stability predictor.
pub trait GraspWorld {
    /// Makes a new random grasp of the object.
    fn random_grasp(&mut self) -> Result<Grasp, TactileError>;
    /// Puts the object down and grasps again, moved by `adjustment` from the last grasp.
    fn regrasp(&mut self, adjustment: &[f64; ADJUSTMENT_DIMS]) -> Result<Grasp, TactileError>;
    /// Lifts and shakes the current grasp: whether the object is still in the hand.
    fn shake(&mut self) -> Result<bool, TactileError>;
}

/// The linear map Δ = W φ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearRegrasp {
    /// W, row-major 6 × n.
    pub weights: Vec<f64>,
    /// Features n.
    pub features: usize,
}

impl LinearRegrasp {
    /// The map of parameter vector θ (length 6n).
    pub fn from_theta(theta: &[f64], features: usize) -> Result<Self, TactileError> {
        if features == 0 || theta.len() != ADJUSTMENT_DIMS * features {
            return Err(TactileError::Shape(format!(
                "a linear regrasp policy on {features} features has {} parameters; got {}",
                ADJUSTMENT_DIMS * features,
                theta.len()
            )));
        }
        Ok(Self {
            weights: theta.to_vec(),
            features,
        })
    }

    /// Δ = W φ.
    pub fn adjust(&self, phi: &[f64]) -> Result<[f64; ADJUSTMENT_DIMS], TactileError> {
        if phi.len() != self.features {
            return Err(TactileError::Shape(format!(
                "the regrasp policy takes {} features; got {}",
                self.features,
                phi.len()
            )));
        }
        let mut out = [0.0; ADJUSTMENT_DIMS];
        for (k, o) in out.iter_mut().enumerate() {
            let row = &self.weights[k * self.features..(k + 1) * self.features];
            *o = row.iter().zip(phi).map(|(w, x)| w * x).sum();
        }
        Ok(out)
    }
}

/// What a regrasp earned (Sec. 4.5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Outcome {
    /// Predicted to fail: 0.
    PredictedFail,
    /// Predicted stable, dropped in the shake: 0.5.
    Dropped,
    /// Predicted stable and held: 1.
    Held,
}

impl Outcome {
    /// The thesis' reward.
    pub fn reward(self) -> f64 {
        match self {
            Self::PredictedFail => 0.0,
            Self::Dropped => 0.5,
            Self::Held => 1.0,
        }
    }
}

/// REPS regrasp-learning settings (defaults: the thesis' 100 regrasps per update, up to
/// three regrasps per failed grasp, 5 features; ours: the initial spread 1 cm, 1 cm,
/// 0.5 cm, 0.1 rad, 0.1 rad, 0.5 rad, and REPS refitting Σ with the old Σ counted as 30
/// samples — the 6 × 5 parameters — because only a tenth of the first regrasps earn a
/// reward, and the plain weighted-ML Σ of ~10 rewarded samples in 30 dimensions collapses
/// exploration onto their span: 0.12 → 0.12 mean reward over 8 updates on the cylinder
/// without the prior, 0.12 → 0.16 with it, `examples/regrasp_reps_input.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegraspConfig {
    /// Features n of the linear map.
    pub features: usize,
    /// Regrasps per policy update.
    pub samples_per_update: usize,
    /// Regrasps per failed grasp at most.
    pub max_regrasps: usize,
    /// Policy updates.
    pub updates: usize,
    /// Initial spread of each adjustment dimension (m, m, m, rad, rad, rad) for unit-variance
    /// features: each of its n weights starts with standard deviation `adjustment_std / √n`.
    pub adjustment_std: [f64; ADJUSTMENT_DIMS],
    /// REPS's KL bound and floors.
    pub reps: RepsConfig,
    /// Seed of the parameter draws.
    pub seed: u64,
}

impl Default for RegraspConfig {
    fn default() -> Self {
        Self {
            features: 5,
            samples_per_update: 100,
            max_regrasps: 3,
            updates: 8,
            adjustment_std: [0.01, 0.01, 0.005, 0.1, 0.1, 0.5],
            reps: RepsConfig {
                prior_samples: 30.0,
                ..RepsConfig::default()
            },
            seed: 0,
        }
    }
}

/// A learning run: the final search distribution and the mean reward of each update's
/// samples (Fig. 4.4's curve; entry i was collected with the distribution after i updates).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegraspRun {
    /// The final search distribution; its mean is the learned policy.
    pub search: GaussianSearch,
    /// Mean reward per batch of samples, one more entry than updates.
    pub mean_reward: Vec<f64>,
}

impl RegraspRun {
    /// The learned (mean) policy.
    pub fn policy(&self, features: usize) -> Result<LinearRegrasp, TactileError> {
        LinearRegrasp::from_theta(self.search.mean.as_slice(), features)
    }
}

/// Learns a linear regrasp policy on `world` by REPS, starting from θ = 0.
pub fn learn_regrasp(
    world: &mut dyn GraspWorld,
    cfg: &RegraspConfig,
) -> Result<RegraspRun, TactileError> {
    if cfg.features == 0 || cfg.samples_per_update < 2 || cfg.max_regrasps == 0 {
        return Err(TactileError::Config(
            "regrasp learning needs features, at least 2 samples per update and 1 regrasp".into(),
        ));
    }
    let dims = ADJUSTMENT_DIMS * cfg.features;
    let per_weight: Vec<f64> = (0..dims)
        .map(|i| cfg.adjustment_std[i / cfg.features] / (cfg.features as f64).sqrt())
        .collect();
    let mut search = GaussianSearch::new(&vec![0.0; dims], &per_weight);
    let mut rng = rng_from_seed(cfg.seed);
    let mut mean_reward = Vec::with_capacity(cfg.updates + 1);
    for update in 0..=cfg.updates {
        let (mut thetas, mut rewards) = (Vec::new(), Vec::new());
        while thetas.len() < cfg.samples_per_update {
            let mut grasp = world.random_grasp()?;
            if grasp.predicted_stable {
                continue;
            }
            for _ in 0..cfg.max_regrasps {
                let theta: DVector<f64> = search.sample(&mut rng);
                let policy = LinearRegrasp::from_theta(theta.as_slice(), cfg.features)?;
                grasp = world.regrasp(&policy.adjust(&grasp.features)?)?;
                let outcome = if !grasp.predicted_stable {
                    Outcome::PredictedFail
                } else if world.shake()? {
                    Outcome::Held
                } else {
                    Outcome::Dropped
                };
                thetas.push(theta);
                rewards.push(outcome.reward());
                if outcome == Outcome::Held || thetas.len() >= cfg.samples_per_update {
                    break;
                }
            }
        }
        mean_reward.push(rewards.iter().sum::<f64>() / rewards.len() as f64);
        if update < cfg.updates {
            let costs: Vec<f64> = rewards.iter().map(|r| -r).collect();
            search.update(&thetas, &costs, &cfg.reps);
        }
    }
    Ok(RegraspRun {
        search,
        mean_reward,
    })
}

#[cfg(test)]
#[path = "regrasp_tests.rs"]
mod tests;
