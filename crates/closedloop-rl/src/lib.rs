//! Learning engines on Burn — policy-gradient RL for any [`closedloop_core::Env`], and the
//! supervised pre-training the thesis' visuomotor policies start from:
//!
//! - [`ppo`]: PPO with many parallel agents (thesis Sec. 7.3.3, Tables A.3–A.4 as presets);
//! - [`trpo`]: TRPO (conjugate gradient + backtracking line search under a KL bound), the
//!   GAIL generator's optimiser (Sec. 6.4);
//! - [`engine`]: either engine behind one interface, and a trained policy;
//! - [`rollout`]: batched on-policy collection shared by both;
//! - [`gae`]: generalised advantage estimation with time-limit bootstrapping;
//! - [`normalizer`]: running observation normalisation;
//! - [`agent`]: the Gaussian actor-critic both engines train;
//! - [`global_policy`]: an MLP global policy for MDGPS (closedloop-traj's `GlobalPolicy`);
//! - [`eval`]: deterministic evaluation;
//! - [`resume`]: a learner's complete state between iterations, for `--resume`;
//! - [`supervised`]: pose pre-training of the visuomotor trunk (Sec. 2.4.4).
//!
//! Not here: tasks and scenes (closedloop-sim), files (closedloop-data).

pub mod agent;
pub mod engine;
mod error;
pub mod eval;
pub mod gae;
pub mod global_policy;
mod learner;
pub mod normalizer;
pub mod ppo;
pub mod resume;
#[cfg(test)]
mod resume_tests;
pub mod rollout;
pub mod supervised;
#[cfg(test)]
mod test_envs;
pub mod trpo;

pub use agent::ActorCritic;
pub use engine::{EngineStats, OnPolicy, OnPolicyConfig, Policy};
pub use error::RlError;
pub use normalizer::ObsNormalizer;
pub use ppo::{IterationStats, Ppo, PpoConfig};
pub use trpo::{Trpo, TrpoConfig};
