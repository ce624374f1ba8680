//! The Time-Contrastive Network of thesis Sec. 5.4.1: an Inception-v3 trunk up to
//! "Mixed_5d" (torchvision's layer names and layouts, so that its ImageNet weights load),
//! then two 3×3 convolutions, a spatial soft-argmax, a fully-connected layer and a 32-unit
//! embedding (optionally L2-normalised). A width multiplier shrinks every layer for CPU runs.
//! Training (multi-view / single-view sampling) lives in closedloop-tcn.

mod adapt;
mod blocks;
mod config;
mod net;
mod order;
mod weights;

pub use blocks::{BasicConv2d, InceptionA};
pub use config::TcnConfig;
pub use net::{InceptionTrunk, Tcn};
pub use order::{OrderClassifier, OrderClassifierConfig};
pub use weights::load_inception_v3;

#[cfg(test)]
mod tests;
