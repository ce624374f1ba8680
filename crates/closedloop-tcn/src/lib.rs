//! `closedloop-tcn`: Time-Contrastive Networks (thesis ch. 5, Appendix A.2).
//!
//! - [`appearance`]: per-sequence nuisance factors (colours, lights, camera placement) with
//!   held-out hue bands.
//! - [`motion`]: scripted palm paths of the pouring analogue — pouring, moving the cup,
//!   spilling, tipping — for either embodiment.
//! - [`generate`]: multi-view sequences rendered from MuJoCo with Table 5.3's attribute
//!   labels and the alignment key frames; [`store`] writes them as LeRobot datasets (one
//!   per split) and [`dataset`] loads them, with the consistency checks; [`plan`] says
//!   how many sequences of which kind each split holds.
//!
//! - [`sampling`]: the multi-view, single-view and shuffle & learn training tuples;
//!   [`train`]: Adam on one objective with selection by validation loss and by validation
//!   classification (Tables 5.1 / 5.2); [`model`]: the trained model, the untrained,
//!   pixel and random baselines as embedders, and checkpoints.
//! - [`metrics`]: the alignment error and the balanced 1-NN attribute classification
//!   error of Sec. 5.4.1; [`evaluate`]: both for one embedder, with throughput and a 2-D
//!   PCA projection.
//! - [`reward`]: the TCN reward of Sec. 5.3.2 as a cost; [`tcn_env`]: the pouring robot
//!   seen through a TCN; [`imitate`]: PILQR imitation of one video (Fig. 5.6);
//!   [`domain`]: per-domain batch-norm statistics (demonstration video, robot camera);
//!   [`reward_check`]: whether a reward ranks a scripted robot pour above non-pours;
//!   [`pose_imitation`]: self-regression of the robot's joints through the TCN (Table 5.4).
//!
//! It does not define the networks or the metric losses (closedloop-nets).

pub mod appearance;
mod batches;
pub mod dataset;
pub mod domain;
pub mod error;
pub mod evaluate;
pub mod generate;
pub mod imitate;
pub mod metrics;
pub mod model;
pub mod motion;
pub mod plan;
pub mod pose_imitation;
pub mod reward;
pub mod reward_check;
pub mod sampling;
pub mod store;
pub mod tcn_env;
pub mod train;
mod train_loss;
pub mod train_resume;

pub use error::TcnError;

#[cfg(test)]
mod dataset_tests;
#[cfg(test)]
mod domain_tests;
#[cfg(test)]
mod generate_tests;
#[cfg(test)]
mod imitate_tests;
#[cfg(test)]
mod metrics_tests;
#[cfg(test)]
mod pose_tests;
#[cfg(test)]
mod reward_check_tests;
#[cfg(test)]
mod train_tests;
