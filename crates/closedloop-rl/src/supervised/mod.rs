//! Supervised pre-training on Burn. [`pose`]: the visuomotor trunk's proxy pose regression
//! (thesis Sec. 2.4.4).

pub mod pose;

pub use pose::{PoseError, PoseTrainConfig, PoseTrainer};
