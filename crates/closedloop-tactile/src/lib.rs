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
//! - [`pca`]: principal component analysis; [`policy_input`]: the whitened components the
//!   regrasp policies read, of the whole descriptor (Sec. 4.4.1) or of its standardised
//!   non-tactile part.
//! - [`general`]: the general regrasping policy, one tanh hidden layer trained by
//!   Levenberg–Marquardt with early stopping (Sec. 4.4.3).
//!
//! - [`regrasp`]: the linear regrasp policies Δ = W φ learned by REPS
//!   (`closedloop_traj::reps`) against any [`regrasp::GraspWorld`] (Sec. 4.4.2, 4.5.2).
//!
//! - [`features`]: a grasp's feature vector (ST-HMP of its fingertips, optionally the
//!   pooled force-torque and finger angles) with its learned dictionary;
//!   [`predictor`]: that extractor, the SVM and the regrasp PCA as one trained artefact.
//! - [`hand`]: the simulated three-finger hand of `hand3_tactile_v1` (MuJoCo, through
//!   `closedloop-sim`): the grasp trials of Sec. 4.5.1 and the [`GraspWorld`] on them.
//! - [`dataset`]: grasp trials as a LeRobot dataset (closedloop-data).
//! - [`transfer`]: the general policy's transfer set from the individual policies.
//! - [`evaluate`]: the Table 4.1 evaluation of a regrasp policy on the simulated hand.
//!
//! It links no network library.

pub mod crossval;
pub mod dataset;
pub mod error;
pub mod evaluate;
pub mod features;
pub mod general;
pub mod hand;
pub mod image;
pub mod ksvd;
mod moments;
pub mod omp;
pub mod pca;
pub mod policy_input;
pub mod predictor;
pub mod regrasp;
pub mod sthmp;
pub mod svm;
pub mod transfer;

pub use crossval::{CrossValidation, cross_validate};
pub use error::TactileError;
pub use features::{GraspFeatureConfig, GraspFeatures, GraspSequence};
pub use general::{GeneralPolicy, GeneralPolicyConfig, LmHistory};
pub use ksvd::{KsvdConfig, LearnedDictionary, learn};
pub use omp::{OmpCoder, SparseCode};
pub use pca::Pca;
pub use policy_input::{InputSource, PolicyInputConfig, PolicyInputs};
pub use predictor::{Assessment, StabilityPredictor};
pub use regrasp::{GraspWorld, LinearRegrasp, RegraspConfig, RegraspRun, learn_regrasp};
pub use sthmp::{StHmp, StHmpConfig, temporal_pool};
pub use svm::{LinearSvm, SvmConfig};
