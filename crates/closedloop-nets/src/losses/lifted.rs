//! Lifted structured embedding loss (Song et al. 2015, Eq. 4): for every positive pair
//! (i, j) with Euclidean distance D_ij,
//! J_ij = log(Σ_{k∈N(i)} exp(m − D_ik) + Σ_{l∈N(j)} exp(m − D_jl)) + D_ij, and the loss is
//! 1/(2|P|) Σ_{(i,j)∈P} max(0, J_ij)² over unordered positive pairs. The log-sum-exp is
//! evaluated with each row's maximum factored out.

use super::pairwise::{BIG, LabelMasks, pairwise_squared_distances};
use crate::NetsError;
use burn::tensor::Tensor;

/// Lifted structured loss.
///
/// # Shapes
/// - `embeddings`: `[batch, dim]`, `labels`: `batch` entries
/// - output: `[1]`
pub fn lifted_structured_loss(
    embeddings: Tensor<2>,
    labels: &[i64],
    margin: f64,
) -> Result<Tensor<1>, NetsError> {
    let [b, _] = embeddings.dims();
    let masks = LabelMasks::for_embeddings(&embeddings, labels)?;
    let device = embeddings.device();
    let off_diag = Tensor::<2>::ones([b, b], &device) - Tensor::<2>::eye(b, &device);
    let d = pairwise_squared_distances(embeddings)
        .clamp_min(1e-16)
        .sqrt()
        .mul(off_diag);
    let diff = d.clone().neg().add_scalar(margin); // m − D
    let not_neg = masks.different.clone().neg() + 1.0;
    // r_i = max over negatives of (m − D_ik); s_i = Σ_k∈N(i) exp(m − D_ik − r_i).
    let r = (diff.clone() - not_neg.mul_scalar(BIG)).max_dim(1).detach(); // [b, 1]
    let s = (diff - r.clone())
        .exp()
        .mul(masks.different.clone())
        .sum_dim(1); // [b, 1]
    let r_i = r.clone().expand([b, b]);
    let r_j = r.transpose().expand([b, b]);
    let m = r_i.clone().max_pair(r_j.clone());
    let total = s.clone().expand([b, b]).mul((r_i - m.clone()).exp())
        + s.transpose().expand([b, b]).mul((r_j - m.clone()).exp());
    let j = m + total.log() + d;
    let per_pair = j.clamp_min(0.0).square().mul(masks.positive);
    // Σ over ordered pairs counts each unordered pair twice and num_positive = 2|P|, so
    // 1/(2|P|) Σ_unordered = ½ Σ_ordered / num_positive.
    Ok(per_pair
        .sum()
        .mul_scalar(0.5)
        .div_scalar(masks.num_positive as f64))
}
