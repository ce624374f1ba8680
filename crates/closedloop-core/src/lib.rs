//! `closedloop-core`: the contracts every other closedloop crate speaks.
//!
//! - [`env`]: the Gymnasium environment contract as Rust types (`reset(seed)`, `step`,
//!   `spec()`, state get/set) and the shared [`check_env`] conformance test.
//! - [`space`]: named, bounded box spaces.
//! - [`trajectory`]: recorded rollouts.
//! - [`cost`]: the thesis' generic loss term l(z) = ½α‖z‖² + β√(γ+‖z‖²) (Eq. A.1).
//! - [`cost_spec`]: task costs as named terms over observation names, shared by the
//!   simulator's reward and the trajectory optimisers' analytic expansions;
//!   [`cost_resolved`] binds them to an observation layout.
//! - [`seed`]: explicit, splittable seeds.
//!
//! This crate knows nothing of MuJoCo or Burn; simulators and networks build on it.

pub mod check;
pub mod cost;
pub mod cost_resolved;
pub mod cost_spec;
pub mod env;
pub mod error;
pub mod seed;
pub mod space;
pub mod trajectory;

pub use check::{CheckEnvError, check_env};
pub use cost::{LossShape, LossTerm};
pub use cost_resolved::{ResolvedCost, StateExpansion, UnknownObservation};
pub use cost_spec::{Component, CostSpec, CostTerm, Schedule, TermKind};
pub use env::{Env, EnvSpec, EnvState, Outcome, Step, StepInfo};
pub use error::CoreError;
pub use seed::{SeedSeq, rng_from_seed};
pub use space::BoxSpace;
pub use trajectory::{Policy, Rollout, Trajectory};
