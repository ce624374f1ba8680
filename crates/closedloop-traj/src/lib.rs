//! `closedloop-traj`: trajectory-centric reinforcement learning (thesis chapters 2–3,
//! Appendix A.1).
//!
//! - [`bench`]: fixed-work timing of one update (the `bench traj` command).
//! - [`controller`]: TVLG controllers p(u|x) = N(Kx + k, C) with stored noise.
//! - [`samples`]: rollouts of a controller from a fixed condition, with costs.
//! - [`dynamics`]: per-step linear-Gaussian dynamics with a GMM/NIW prior.
//! - [`cost`]: quadratic cost approximation (analytic for l(z) terms, finite differences
//!   otherwise).
//! - [`eval`]: noise-free evaluation rollouts with cost, final distance and success.
//! - [`forward`]: state–action marginals, expected cost and per-step KL.
//! - [`init`]: initial controllers (the reference's `init_lqr` PD around x₀).
//! - [`lqr`]: LQR-FLM with a KL bound per step (A.1.1).
//! - [`pi2`]: PI2 with per-step temperatures from the KL dual (Eq. 3.4).
//! - [`pilqr`]: PILQR, LQR-FLM then PI2 on the cost residuals (Algorithm 2).
//! - [`policy`]: the global-policy trait MDGPS trains, its linearisation, a linear policy.
//! - [`policy_fit`]: the policy's linearisation by regression on the sampled states.
//! - [`reps`]: episodic REPS over a Gaussian search distribution (reused by ch. 4 and 7).
//! - [`trainer`]: the resumable iteration driver: local controllers, MDGPS with local or
//!   global policy sampling, and the PI-GPS-W and REPS baselines (Algorithm 1, Sec. 2.4,
//!   3.5).
//!
//! The crate runs any [`closedloop_core::Env`]; it links neither MuJoCo nor Burn.

pub mod bench;
pub mod controller;
pub mod cost;
pub mod dynamics;
pub mod error;
pub mod eval;
pub mod forward;
pub mod init;
pub mod lqr;
pub mod noise;
pub mod pi2;
pub mod pilqr;
pub mod policy;
pub mod policy_fit;
pub mod policy_subset;
pub mod reps;
pub mod samples;
pub mod spd;
pub mod trainer;

pub use controller::Tvlg;
pub use error::TrajError;
pub use init::{InitController, InitLqr};
pub use noise::Noise;
pub use samples::{Condition, NoisyPolicy, Samples};
pub use trainer::{
    Algo, GlobalTargets, IterationStats, Linearization, LqrBound, PolicyWeights, Scheme,
    TrainConfig, Trainer,
};

#[cfg(test)]
mod lq_bound_tests;
#[cfg(test)]
mod lq_global_tests;
#[cfg(test)]
mod lq_tests;
