//! Metric-learning losses of the TCN (thesis Sec. 5.3, 5.4.1): triplet with semi-hard
//! negative mining (Schroff et al. 2015), npairs (Sohn 2016) and lifted structured
//! embedding (Song et al. 2015), and the explicit-triplet margin loss of the single-view TCN.
//! The batch losses take embeddings and integer labels (same label =
//! positive pair); the label masks are built on the host, the distances and the loss on the
//! device so that gradients reach the embeddings.

mod lifted;
mod margin;
mod npairs;
mod pairwise;
mod triplet;

pub use lifted::lifted_structured_loss;
pub use margin::triplet_margin_loss;
pub use npairs::npairs_loss;
pub use pairwise::{LabelMasks, pairwise_squared_distances, same_label_mask};
pub use triplet::triplet_semihard_loss;

/// Default triplet margin (thesis Sec. 5.4.1 uses 0.2).
pub const TRIPLET_MARGIN: f64 = 0.2;
/// Default lifted-structured margin (Song et al. 2015).
pub const LIFTED_MARGIN: f64 = 1.0;
/// Default npairs L2 regularisation of the embeddings (Sohn 2016).
pub const NPAIRS_REG: f64 = 0.002;

#[cfg(test)]
mod tests;
