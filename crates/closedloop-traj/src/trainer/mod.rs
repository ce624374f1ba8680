//! The iteration driver: sample, fit, update local policies, train the global policy.
//!
//! - `Scheme::Local`: one TVLG controller per fixed condition, optimised by LQR-FLM, PI2
//!   or PILQR (Sec. 3.6.1's single-condition comparisons).
//! - `Scheme::Mdgps`: the same local sampling, but each local step is constrained against
//!   the global policy's linearisation (after its first fit), and the global policy is
//!   regressed onto the optimised local controls, weighted by the local controllers'
//!   precisions, with Σ_π from their mean precision (the reference's rule;
//!   `PolicyWeights::Uniform` is the plain average) (Sec. 2.4.2, 3.5). This is also the
//!   "initialisation by local sampling on fixed instances" of Sec. 2.4.3. With
//!   `sample_on_policy` the rollouts come from the noisy global policy after its first fit
//!   (the reference's on-policy MDGPS).
//! - The global-sampling schemes are in [`global`].
//!
//! The trainer's state serialises (JSON) so a killed run resumes at its last iteration;
//! the dynamics prior is rebuilt from the next samples.

mod config;
mod driver;
mod global;
mod local;
mod mdgps;
mod replay;

pub use config::{
    Algo, GlobalTargets, Linearization, LqrBound, PolicyWeights, Scheme, TrainConfig,
};
pub use driver::{IterationStats, Trainer};
pub use local::{LocalState, LocalStats};
pub use replay::{FitBatch, ReplayBuffer};
