//! Explicit-triplet margin loss (the single-view TCN of thesis Sec. 5.3.1, whose anchor,
//! positive and negative are drawn by the sampler rather than mined in the batch):
//! mean over rows of max(0, ‖a − p‖² − ‖a − n‖² + margin).

use crate::NetsError;
use crate::convert::expect_dims;
use burn::tensor::Tensor;

/// Margin loss of given (anchor, positive, negative) rows.
///
/// # Shapes
/// - `anchors`, `positives`, `negatives`: `[batch, dim]`
/// - output: `[1]`
pub fn triplet_margin_loss(
    anchors: Tensor<2>,
    positives: Tensor<2>,
    negatives: Tensor<2>,
    margin: f64,
) -> Result<Tensor<1>, NetsError> {
    let [b, d] = anchors.dims();
    if b == 0 {
        return Err(NetsError::Config(
            "triplet margin loss needs a non-empty batch".into(),
        ));
    }
    expect_dims("positives", &positives, [Some(b), Some(d)])?;
    expect_dims("negatives", &negatives, [Some(b), Some(d)])?;
    let dp = (anchors.clone() - positives).square().sum_dim(1);
    let dn = (anchors - negatives).square().sum_dim(1);
    Ok((dp - dn).add_scalar(margin).clamp_min(0.0).mean())
}
