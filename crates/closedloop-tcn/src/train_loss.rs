//! The loss of one training or validation batch for each objective of [`super::train`]
//! (thesis Sec. 5.3.1 / 5.4.1): multi-view triplet (semi-hard), npairs and lifted
//! structured losses per sequence group, single-view triplets, shuffle & learn's order
//! classification.

use crate::TcnError;
use crate::batches::Batch;
use crate::dataset::SequenceSet;
use crate::model::{TcnModel, images};
use crate::sampling::FrameRef;
use crate::train::{Method, TrainConfig};
use burn::tensor::activation::log_softmax;
use burn::tensor::{Device, Int, Tensor};
use closedloop_nets::losses::{
    LIFTED_MARGIN, NPAIRS_REG, TRIPLET_MARGIN, lifted_structured_loss, npairs_loss,
    triplet_margin_loss, triplet_semihard_loss,
};

impl TrainConfig {
    /// The batch's mean loss and the number of images it ran through the net.
    pub(crate) fn loss(
        &self,
        model: &TcnModel,
        set: &SequenceSet,
        batch: &Batch,
        device: &Device,
    ) -> Result<(Tensor<1>, usize), TcnError> {
        match batch {
            Batch::Pairs(groups) => {
                // One forward pass over every group's anchors then positives; one loss per
                // group (its sequence's instants are each other's negatives), averaged.
                let all: Vec<FrameRef> = groups
                    .iter()
                    .flat_map(|b| b.anchors.iter().chain(&b.positives))
                    .copied()
                    .collect();
                let e = model.tcn.forward(images(set, &all, device)?)?;
                let mut total: Option<Tensor<1>> = None;
                let mut at = 0;
                for b in groups {
                    let n = b.anchors.len();
                    let g = e.clone().slice(at..at + 2 * n);
                    at += 2 * n;
                    let labels: Vec<i64> = b.labels.iter().chain(&b.labels).copied().collect();
                    let loss = match self.method {
                        Method::MvNpairs => npairs_loss(
                            g.clone().slice(0..n),
                            g.slice(n..2 * n),
                            &b.labels,
                            NPAIRS_REG,
                        )?,
                        Method::MvLifted => lifted_structured_loss(g, &labels, LIFTED_MARGIN)?,
                        _ => triplet_semihard_loss(g, &labels, TRIPLET_MARGIN)?,
                    };
                    total = Some(match total {
                        Some(t) => t + loss,
                        None => loss,
                    });
                }
                let total = total.ok_or_else(|| TcnError::Config("an empty batch".into()))?;
                Ok((total / groups.len() as f32, all.len()))
            }
            Batch::Tuples(b) => {
                let n = b.rows.len();
                let all: Vec<FrameRef> = (0..3)
                    .flat_map(|k| b.rows.iter().map(move |r| r[k]))
                    .collect();
                let e = model.tcn.forward(images(set, &all, device)?)?;
                let part = |k: usize| e.clone().slice(k * n..(k + 1) * n);
                let loss = match (&model.order, self.method) {
                    (Some(order), Method::ShuffleLearn) => {
                        let logp = log_softmax(order.forward(part(0), part(1), part(2)), 1);
                        let target = Tensor::<1, Int>::from_data(b.classes.as_slice(), device)
                            .reshape([n, 1]);
                        logp.gather(1, target).mean().neg()
                    }
                    _ => triplet_margin_loss(part(0), part(1), part(2), TRIPLET_MARGIN)?,
                };
                Ok((loss, 3 * n))
            }
        }
    }
}
