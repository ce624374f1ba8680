//! Triplet loss with semi-hard negative mining (Schroff et al. 2015, FaceNet Sec. 3.2) over
//! all anchor-positive pairs of a batch.
//!
//! With squared distances D: for every ordered positive pair (a, p), the negative is the
//! closest n with D(a,n) > D(a,p) (semi-hard); when no such n exists, the farthest negative
//! of a. The loss is the mean over positive pairs of max(0, D(a,p) − D(a,n) + margin).

use super::pairwise::{BIG, LabelMasks, pairwise_squared_distances};
use crate::NetsError;
use burn::tensor::Tensor;

/// Semi-hard triplet loss.
///
/// # Shapes
/// - `embeddings`: `[batch, dim]`, `labels`: `batch` entries
/// - output: `[1]`
pub fn triplet_semihard_loss(
    embeddings: Tensor<2>,
    labels: &[i64],
    margin: f64,
) -> Result<Tensor<1>, NetsError> {
    let [b, _] = embeddings.dims();
    let masks = LabelMasks::for_embeddings(&embeddings, labels)?;
    let d = pairwise_squared_distances(embeddings);
    let d_ap = d.clone().reshape([b, b, 1]);
    let d_an = d.clone().reshape([b, 1, b]);
    let neg = masks.different.clone().reshape([b, 1, b]);
    // semi-hard[a, p, n]: n is a negative of a and farther from a than p is.
    let farther = d_an.clone().greater(d_ap).float();
    let semi = neg.mul(farther);
    let has = semi.clone().sum_dim(2).greater_elem(0.0).reshape([b, b]);
    let outside = (d_an + (semi.neg() + 1.0).mul_scalar(BIG))
        .min_dim(2)
        .reshape([b, b]);
    let inside = (d.clone() - (masks.different.clone().neg() + 1.0).mul_scalar(BIG))
        .max_dim(1)
        .expand([b, b]);
    let negative = inside.mask_where(has, outside);
    let loss = (d - negative).add_scalar(margin).clamp_min(0.0);
    Ok(loss
        .mul(masks.positive)
        .sum()
        .div_scalar(masks.num_positive as f64))
}
