//! Multi-class N-pair loss (Sohn 2016, Eq. 4 with the L2 embedding regulariser of Sec. 3.2.2):
//! a softmax cross-entropy over the similarities `f_a · f_p` of every anchor with every
//! positive, the targets spread uniformly over the positives of the anchor's label.

use super::pairwise::same_label_mask;
use crate::NetsError;
use burn::tensor::Tensor;
use burn::tensor::activation::log_softmax;

/// N-pair loss plus `reg * 0.25 * (mean ‖f_a‖² + mean ‖f_p‖²)`.
///
/// # Shapes
/// - `anchors`, `positives`: `[batch, dim]`, `labels`: `batch` entries
/// - output: `[1]`
pub fn npairs_loss(
    anchors: Tensor<2>,
    positives: Tensor<2>,
    labels: &[i64],
    reg: f64,
) -> Result<Tensor<1>, NetsError> {
    let [b, dim] = anchors.dims();
    crate::convert::expect_dims("anchors", &anchors, [Some(labels.len()), None])?;
    crate::convert::expect_dims("positives", &positives, [Some(b), Some(dim)])?;
    let device = anchors.device();
    let b_f = b as f64;
    if b == 0 {
        return Err(NetsError::Config("npairs needs a non-empty batch".into()));
    }
    // Every anchor has its own positive, so distinct labels are the normal case here.
    let same = same_label_mask(labels, &device);
    let l2 = (anchors.clone().square().sum().div_scalar(b_f)
        + positives.clone().square().sum().div_scalar(b_f))
    .mul_scalar(0.25 * reg);
    let logits = anchors.matmul(positives.transpose());
    let targets = same.clone().div(same.sum_dim(1));
    let xent = targets
        .mul(log_softmax(logits, 1))
        .sum()
        .neg()
        .div_scalar(b_f);
    Ok(xent + l2)
}
