//! The TCN reward of thesis Sec. 5.3.2: for the robot's embedding v_t and the
//! demonstration's w_t at the same step,
//! R(v_t, w_t) = −α‖w_t − v_t‖² − β√(γ + ‖w_t − v_t‖²),
//! the squared distance for precision near the demonstration and the Huber-like root for
//! a gradient far from it. As a cost it is Eq. A.1's l(z) on z = v_t − w_t with
//! l's α = 2α (l carries ½α‖z‖²), so the trajectory optimisers get its analytic
//! expansion; [`cost_spec`] builds that term over the observation names of
//! [`crate::tcn_env::TcnEnv`].

use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use serde::{Deserialize, Serialize};

/// Weights of the reward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TcnReward {
    /// Weight of the squared distance.
    pub alpha: f64,
    /// Weight of the root term.
    pub beta: f64,
    /// Smoothing inside the root.
    pub gamma: f64,
    /// Weight of the action cost ‖u‖² (the servo targets, m and rad: a small pull towards
    /// the origin, kept small).
    pub action: f64,
}

impl Default for TcnReward {
    fn default() -> Self {
        Self {
            alpha: 1.0,
            beta: 1.0,
            gamma: LossTerm::DEFAULT_GAMMA,
            action: 1e-4,
        }
    }
}

impl TcnReward {
    /// R(v, w).
    pub fn value(&self, v: &[f32], w: &[f32]) -> f64 {
        let d: f64 = v
            .iter()
            .zip(w)
            .map(|(a, b)| (f64::from(*a) - f64::from(*b)).powi(2))
            .sum();
        -self.alpha * d - self.beta * (self.gamma + d).sqrt()
    }
}

/// Observation name of embedding dimension `k` of the current frame.
pub fn feature_name(k: usize) -> String {
    format!("tcn:{k}")
}

/// Observation name of dimension `k` of the demonstration's embedding at this step.
pub fn target_name(k: usize) -> String {
    format!("tcn_target:{k}")
}

/// The reward as a cost over `dim` embedding dimensions.
pub fn cost_spec(reward: &TcnReward, dim: usize) -> CostSpec {
    CostSpec {
        terms: vec![
            CostTerm {
                name: "tcn".into(),
                kind: TermKind::State {
                    loss: LossTerm {
                        alpha: 2.0 * reward.alpha,
                        beta: reward.beta,
                        gamma: reward.gamma,
                        shape: closedloop_core::LossShape::Sqrt,
                    },
                    z: (0..dim)
                        .map(|k| Component::diff(&feature_name(k), &target_name(k)))
                        .collect(),
                },
                weight: Schedule::Constant(1.0),
            },
            CostTerm {
                name: "action".into(),
                kind: TermKind::Action,
                weight: Schedule::Constant(reward.action),
            },
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::ResolvedCost;

    #[test]
    fn the_cost_is_minus_the_reward() {
        let r = TcnReward::default();
        let (v, w) = ([0.3f32, -0.2], [0.1f32, 0.4]);
        let names: Vec<String> = (0..2)
            .map(feature_name)
            .chain((0..2).map(target_name))
            .collect();
        let cost = ResolvedCost::resolve(&cost_spec(&r, 2), &names).expect("resolve");
        let x: Vec<f64> = v.iter().chain(&w).map(|&a| f64::from(a)).collect();
        let c: f64 = cost.terms(&x, &[0.0], 0).iter().map(|(_, c)| c).sum();
        assert!(
            (c + r.value(&v, &w)).abs() < 1e-6,
            "{c} vs {}",
            r.value(&v, &w)
        );
        assert!(
            r.value(&w, &w) > r.value(&v, &w),
            "best at the demonstration"
        );
    }
}
