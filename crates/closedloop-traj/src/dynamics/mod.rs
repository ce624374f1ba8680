//! Time-varying linear-Gaussian dynamics p(x_{t+1} | x_t, u_t) = N(F_t [x_t; u_t] + f_t, Σ_t)
//! fitted from rollouts (thesis Sec. 3.3.1), with a Gaussian-mixture prior over all
//! transitions turned into a normal-inverse-Wishart prior per step (Levine & Abbeel 2014),
//! so that a handful of rollouts per step suffices.
//!
//! What this does not do: learn global or neural dynamics models.

mod fit;
mod gmm;
mod prior;

pub use fit::{DynamicsConfig, LinearDynamics, fit_dynamics};
pub use gmm::{EmConfig, Gmm};
pub use prior::{DynamicsPrior, PriorConfig};
