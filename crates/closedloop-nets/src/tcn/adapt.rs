//! Batch-norm statistics re-estimated on one domain's images (AdaBN, Li et al. 2016): the
//! TCN's running averages are replaced by the batch statistics of the given images, layer
//! by layer in the order of the forward pass, and nothing else changes. A TCN trained on
//! one-sequence batches has learned to see every video normalised by its own statistics;
//! adapting it to a video (or to a camera's view of a robot) gives it that normalisation
//! at inference, without the transductive dependence of every frame on every other. The
//! per-image alternative, [`Tcn::with_instance_norm`], is here too. Neither trains any
//! parameter.

use super::blocks::{BasicConv2d, InceptionA};
use super::net::{InceptionTrunk, Tcn};
use crate::NetsError;
use burn::module::Module;
use burn::nn::BatchNorm;
use burn::tensor::Tensor;

impl InceptionA {
    fn convs(&mut self) -> [&mut BasicConv2d; 7] {
        [
            &mut self.branch1x1,
            &mut self.branch5x5_1,
            &mut self.branch5x5_2,
            &mut self.branch3x3dbl_1,
            &mut self.branch3x3dbl_2,
            &mut self.branch3x3dbl_3,
            &mut self.branch_pool,
        ]
    }
}

impl InceptionTrunk {
    fn convs(&mut self) -> Vec<&mut BasicConv2d> {
        let mut out = vec![
            &mut self.Conv2d_1a_3x3,
            &mut self.Conv2d_2a_3x3,
            &mut self.Conv2d_2b_3x3,
            &mut self.Conv2d_3b_1x1,
            &mut self.Conv2d_4a_3x3,
        ];
        for m in [&mut self.Mixed_5b, &mut self.Mixed_5c, &mut self.Mixed_5d] {
            out.extend(m.convs());
        }
        out
    }

    /// Every batch norm of the trunk, in forward order.
    pub fn batch_norms(&mut self) -> Vec<&mut BatchNorm> {
        self.convs().into_iter().map(|c| &mut c.bn).collect()
    }
}

impl Tcn {
    /// A copy of this TCN whose batch norms' running statistics are those of `images`
    /// (each layer's statistics over the batch, as training computes them), on `images`'
    /// device without autodiff and in validation mode: it then embeds any frame with
    /// those fixed statistics. One forward pass of the whole batch on the autodiff
    /// version of the device does it, so give it as many frames as the statistics should
    /// span. No parameter changes.
    ///
    /// # Shapes
    /// - `images`: `[n, 3, height, width]`, n ≥ 1 (n·h'·w' values per channel and layer)
    pub fn adapt_batch_norm(&self, images: Tensor<4>) -> Result<Tcn, NetsError> {
        let device = images.device();
        let plain = if device.is_autodiff() {
            device.clone().inner()
        } else {
            device.clone()
        };
        let autodiff = plain.clone().autodiff();
        let mut net = self.clone().to_device(&autodiff).train();
        let mut momenta = Vec::new();
        for bn in net.trunk.batch_norms() {
            momenta.push(bn.momentum);
            bn.momentum = 1.0;
        }
        net.forward(images.to_device(&autodiff))?;
        for (bn, m) in net.trunk.batch_norms().into_iter().zip(momenta) {
            bn.momentum = m;
        }
        Ok(net.valid().to_device(&plain))
    }

    /// This TCN normalising every image by its own per-channel statistics over its pixels
    /// (`true`: an instance normalisation with the batch norms' learnt scale and shift —
    /// what training mode computes for a batch of one image) or by the running averages
    /// (`false`, the default). Causal and on any device: an image's embedding depends on
    /// that image only.
    pub fn with_instance_norm(mut self, on: bool) -> Self {
        for c in self.trunk.convs() {
            c.instance_norm = on;
        }
        self
    }
}
