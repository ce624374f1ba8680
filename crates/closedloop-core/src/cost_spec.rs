//! Task costs as data: named terms over *observation names*, so that the simulator's reward
//! and a trajectory optimiser's analytic cost expansion come from one description.
//!
//! A state term is w_t · l(z) with l the thesis' loss (Eq. A.1) and z a vector whose
//! components are differences of observed quantities, `x[plus] − x[minus] − offset`; an
//! action term is w_t · ‖u‖². The reward of step t (after applying u_t) is
//! −Σ terms evaluated on the observation *after* the step. Weights may vary with time as in
//! Appendix A.1.3 (the door task's quadratic ramp, its switch of reach target at step 25).
//!
//! [`crate::cost_resolved::ResolvedCost`] binds a spec to an observation layout.

use crate::LossTerm;
use serde::{Deserialize, Serialize};

/// One component of a term's z vector: `x[plus] − x[minus] − offset + Σ c_j x[n_j]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Component {
    /// Observation name added.
    pub plus: String,
    /// Observation name subtracted, if any.
    pub minus: Option<String>,
    /// Constant subtracted.
    pub offset: f64,
    /// Further observations with their coefficients (e.g. a midpoint of two sites).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra: Vec<(String, f64)>,
}

impl Component {
    /// `x[plus] − x[minus]`.
    pub fn diff(plus: &str, minus: &str) -> Self {
        Self {
            plus: plus.into(),
            minus: Some(minus.into()),
            offset: 0.0,
            extra: Vec::new(),
        }
    }
    /// `½(x[a] + x[b]) − x[minus]`: the midpoint of two observed points minus a third.
    pub fn midpoint_minus(a: &str, b: &str, minus: &str) -> Self {
        Self {
            extra: vec![(a.into(), -0.5), (b.into(), 0.5)],
            ..Self::diff(a, minus)
        }
    }
    /// `x[plus:a] − x[minus:a]` for each axis suffix `a` (e.g. `site:tip` − `body:target`
    /// over `["x", "y"]`).
    pub fn axes(plus: &str, minus: &str, axes: &[&str]) -> Vec<Self> {
        axes.iter()
            .map(|a| Self::diff(&format!("{plus}:{a}"), &format!("{minus}:{a}")))
            .collect()
    }
    /// `x[plus] − offset`.
    pub fn minus_const(plus: &str, offset: f64) -> Self {
        Self {
            plus: plus.into(),
            minus: None,
            offset,
            extra: Vec::new(),
        }
    }
}

/// How a term's weight varies with the step index t ∈ [0, T).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Schedule {
    /// w_t = w.
    Constant(f64),
    /// w_t = scale · ((t+1)/T)² (Appendix A.1.3, door: the hinge term ramps up).
    QuadraticRamp {
        /// Weight at the last step.
        scale: f64,
        /// Horizon T.
        horizon: usize,
    },
    /// w_t = weight for `from ≤ t < to`, else 0 (time-switched terms).
    Window {
        /// Weight inside the window.
        weight: f64,
        /// First step of the window.
        from: usize,
        /// One past the last step.
        to: usize,
    },
}

impl Schedule {
    /// The weight at step `t`.
    pub fn at(&self, t: usize) -> f64 {
        match *self {
            Schedule::Constant(w) => w,
            Schedule::QuadraticRamp { scale, horizon } => {
                let s = (t + 1) as f64 / horizon.max(1) as f64;
                scale * s * s
            }
            Schedule::Window { weight, from, to } => {
                if (from..to).contains(&t) {
                    weight
                } else {
                    0.0
                }
            }
        }
    }
}

/// What a term measures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum TermKind {
    /// l(z) over observation differences.
    State {
        /// The loss.
        loss: LossTerm,
        /// The components of z.
        z: Vec<Component>,
    },
    /// l(s_t z) over observation differences: z scaled by a schedule inside the loss (the
    /// reference implementation's ramped log term, ½β log(γ + s_t²‖z‖²)).
    ScaledState {
        /// The loss.
        loss: LossTerm,
        /// The components of z.
        z: Vec<Component>,
        /// s_t.
        scale: Schedule,
    },
    /// ‖u‖² over all action dimensions.
    Action,
    /// Σ_i c_i u_i²: per-dimension weights (the reference's `CostAction` with `wu` =
    /// 5e-5 / PR2_GAINS on the door). Dimensions past the end of `weights` get 0.
    WeightedAction {
        /// c_i, one per action dimension.
        weights: Vec<f64>,
    },
}

/// A named, weighted cost term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CostTerm {
    /// Name reported in reward terms (`distance`, `torque`, ...).
    pub name: String,
    /// The measured quantity.
    pub kind: TermKind,
    /// Weight over time.
    pub weight: Schedule,
}

/// A task's cost: the sum of its terms.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CostSpec {
    /// The terms, in reporting order.
    pub terms: Vec<CostTerm>,
}
