//! The shuffle & learn order classifier (Misra et al. 2016, the baseline of thesis
//! Table 5.1): three frames' embeddings, concatenated, through one linear layer to two
//! logits (in order / shuffled). Only the baseline's training uses it; the embedding is the
//! TCN's.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Tensor};

/// Config of [`OrderClassifier`].
#[derive(Config, Debug)]
pub struct OrderClassifierConfig {
    /// Embedding size of one frame.
    pub embedding: usize,
}

/// Linear classifier over three concatenated embeddings.
#[derive(Module, Debug)]
pub struct OrderClassifier {
    /// `[3 · embedding] → [2]`.
    pub linear: Linear,
}

impl OrderClassifierConfig {
    /// Builds the classifier.
    pub fn init(&self, device: &Device) -> OrderClassifier {
        OrderClassifier {
            linear: LinearConfig::new(3 * self.embedding, 2).init(device),
        }
    }
}

impl OrderClassifier {
    /// Logits of (in order, shuffled).
    ///
    /// # Shapes
    /// - `a`, `b`, `c`: `[batch, embedding]` (the frames in the order shown)
    /// - output: `[batch, 2]`
    pub fn forward(&self, a: Tensor<2>, b: Tensor<2>, c: Tensor<2>) -> Tensor<2> {
        self.linear.forward(Tensor::cat(vec![a, b, c], 1))
    }
}
