//! Pairwise distances and label masks shared by the metric losses.

use crate::NetsError;
use burn::tensor::{Device, Tensor, TensorData};

/// Squared Euclidean distances with an exactly zero diagonal, clamped at 0.
///
/// # Shapes
/// - `x`: `[batch, dim]`
/// - output: `[batch, batch]`
pub fn pairwise_squared_distances(x: Tensor<2>) -> Tensor<2> {
    let [b, _] = x.dims();
    let sq = x.clone().square().sum_dim(1); // [b, 1]
    let gram = x.clone().matmul(x.transpose());
    let d = sq.clone() + sq.transpose() - gram.mul_scalar(2.0);
    let off_diag = Tensor::<2>::ones([b, b], &d.device()) - Tensor::<2>::eye(b, &d.device());
    d.clamp_min(0.0).mul(off_diag)
}

/// Label masks, as 0/1 float tensors `[batch, batch]`.
#[derive(Debug, Clone)]
pub struct LabelMasks {
    /// `same[i][j] = 1` when labels i and j are equal (diagonal included).
    pub same: Tensor<2>,
    /// `1 - same`.
    pub different: Tensor<2>,
    /// `same` without the diagonal: the positive pairs.
    pub positive: Tensor<2>,
    /// Number of ordered positive pairs.
    pub num_positive: usize,
}

impl LabelMasks {
    /// The masks of `labels` for an embedding batch, checking one label per row.
    pub fn for_embeddings(embeddings: &Tensor<2>, labels: &[i64]) -> Result<Self, NetsError> {
        crate::convert::expect_dims("embeddings", embeddings, [Some(labels.len()), None])?;
        Self::new(labels, &embeddings.device())
    }

    /// Builds the masks of `labels`; a batch without a positive pair or without any
    /// negative is an error, since every loss here would be undefined.
    pub fn new(labels: &[i64], device: &Device) -> Result<Self, NetsError> {
        let b = labels.len();
        let mut positive = vec![0.0f32; b * b];
        let mut num_positive = 0;
        let mut any_negative = false;
        for i in 0..b {
            for j in 0..b {
                if labels[i] == labels[j] {
                    if i != j {
                        positive[i * b + j] = 1.0;
                        num_positive += 1;
                    }
                } else {
                    any_negative = true;
                }
            }
        }
        if num_positive == 0 || !any_negative {
            return Err(NetsError::Config(format!(
                "a metric-loss batch needs at least one positive pair and one negative \
                 (got {b} labels, {num_positive} positive pairs)"
            )));
        }
        let same = same_label_mask(labels, device);
        let different = Tensor::<2>::ones([b, b], device) - same.clone();
        Ok(Self {
            same,
            different,
            positive: Tensor::from_data(TensorData::new(positive, [b, b]), device),
            num_positive,
        })
    }
}

/// `1` where labels i and j are equal (diagonal included), as a float tensor `[b, b]`.
pub fn same_label_mask(labels: &[i64], device: &Device) -> Tensor<2> {
    let b = labels.len();
    let v: Vec<f32> = (0..b * b)
        .map(|k| f32::from(u8::from(labels[k / b] == labels[k % b])))
        .collect();
    Tensor::from_data(TensorData::new(v, [b, b]), device)
}

/// Large offset that takes masked-out entries out of a min / max.
pub(crate) const BIG: f64 = 1e9;
