//! `closedloop-tactile`: tactile regrasping (thesis ch. 4), its feature and learning side.
//!
//! - [`image`]: a BioTac-like fingertip's 19 electrodes as a 5 × 5 tactile image with the
//!   virtual electrodes V1, V2 (Sec. 4.3.1, Fig. 4.2), and its p × p patches.
//! - [`omp`]: Batch-OMP sparse coding against unit-norm codewords (Sec. 4.3.2).
//! - [`ksvd`]: K-SVD dictionary learning (Sec. 4.3.2).
//! - [`sthmp`]: ST-HMP — spatial and temporal pyramid max-pooling of the sparse codes into
//!   one descriptor per tactile sequence, and the temporal pooling of non-tactile signals
//!   (Sec. 4.3.3).
//! - [`svm`]: the linear SVM grasp-stability predictor (dual coordinate descent);
//!   [`crossval`]: its stratified k-fold cross-validation (Sec. 4.5.1).
//! - [`pca`]: the principal components the regrasp policies read (Sec. 4.4.1).
//! - [`general`]: the general regrasping policy, one tanh hidden layer trained by
//!   Levenberg–Marquardt with early stopping (Sec. 4.4.3).
//!
//! - [`regrasp`]: the linear regrasp policies Δ = W φ learned by REPS
//!   (`closedloop_traj::reps`) against any [`regrasp::GraspWorld`] (Sec. 4.4.2, 4.5.2).
//!
//! Not yet here (issue 10): the simulated three-finger hand's grasp trials (the world
//! the regrasp learner acts on). It links no simulator and no network library.

pub mod crossval;
pub mod error;
pub mod general;
pub mod image;
pub mod ksvd;
mod moments;
pub mod omp;
pub mod pca;
pub mod regrasp;
pub mod sthmp;
pub mod svm;

pub use crossval::{CrossValidation, cross_validate};
pub use error::TactileError;
pub use general::{GeneralPolicy, GeneralPolicyConfig, LmHistory};
pub use ksvd::{KsvdConfig, LearnedDictionary, learn};
pub use omp::{OmpCoder, SparseCode};
pub use pca::Pca;
pub use regrasp::{GraspWorld, LinearRegrasp, RegraspConfig, RegraspRun, learn_regrasp};
pub use sthmp::{StHmp, StHmpConfig, temporal_pool};
pub use svm::{LinearSvm, SvmConfig};
