//! Spatial soft-argmax (Levine et al. 2016; thesis Fig. 2.2 and Sec. 5.4.1): for each
//! channel, a softmax over the H×W positions and the expected image coordinates under it.
//!
//! Coordinates are in [-1, 1]: x runs along the width (left → right), y along the height
//! (top → bottom), pixel centres at `-1 + 2 i / (n - 1)` (0 for a dimension of size 1).
//! The temperature divides the logits; it is either fixed or learned. A learned one is
//! stored as its logarithm (`log_temperature`, one element): the gradient of the plain
//! temperature scales as 1/T², which lets a gradient step drive a small T up by orders of
//! magnitude (flattening every softmax) or below zero; in log space steps are relative.

use burn::config::Config;
use burn::module::{Module, Param};
use burn::tensor::activation::softmax;
use burn::tensor::{Device, Tensor, TensorData};

/// Config of [`SpatialSoftArgmax`].
#[derive(Config, Debug)]
pub struct SpatialSoftArgmaxConfig {
    /// Softmax temperature (initial value when learned).
    #[config(default = 1.0)]
    pub temperature: f64,
    /// Whether the temperature is a trained parameter.
    #[config(default = false)]
    pub learn_temperature: bool,
}

/// Per-channel expected 2-D position of a feature map.
#[derive(Module, Debug)]
pub struct SpatialSoftArgmax {
    /// Learned log-temperature `[1]`, when enabled.
    pub log_temperature: Option<Param<Tensor<1>>>,
    /// Fixed temperature, used when none is learned.
    #[module(skip)]
    pub fixed_temperature: f64,
}

impl SpatialSoftArgmaxConfig {
    /// Builds the layer on `device`.
    pub fn init(&self, device: &Device) -> SpatialSoftArgmax {
        let log_temperature = self.learn_temperature.then(|| {
            Param::from_tensor(Tensor::from_data(
                TensorData::new(vec![self.temperature.ln() as f32], [1]),
                device,
            ))
        });
        SpatialSoftArgmax {
            log_temperature,
            fixed_temperature: self.temperature,
        }
    }
}

/// Positions `-1 + 2 i / (n - 1)` for `i in 0..n` (0 when `n == 1`).
pub fn unit_positions(n: usize) -> Vec<f32> {
    (0..n)
        .map(|i| {
            if n > 1 {
                -1.0 + 2.0 * i as f32 / (n - 1) as f32
            } else {
                0.0
            }
        })
        .collect()
}

impl SpatialSoftArgmax {
    /// Expected coordinates per channel.
    ///
    /// # Shapes
    /// - `features`: `[batch, channels, height, width]`
    /// - output: `[batch, 2 * channels]`, ordered `(x_0, y_0, x_1, y_1, …)`
    pub fn forward(&self, features: Tensor<4>) -> Tensor<2> {
        let [b, c, h, w] = features.dims();
        let device = features.device();
        let logits = features.reshape([b, c, h * w]);
        let logits = match &self.log_temperature {
            Some(t) => logits.div(t.val().exp().reshape([1, 1, 1])),
            None => logits.div_scalar(self.fixed_temperature),
        };
        let p = softmax(logits, 2);
        let xs = unit_positions(w);
        let ys = unit_positions(h);
        let mut px = Vec::with_capacity(h * w);
        let mut py = Vec::with_capacity(h * w);
        for &y in &ys {
            for &x in &xs {
                px.push(x);
                py.push(y);
            }
        }
        let px = Tensor::<3>::from_data(TensorData::new(px, [1, 1, h * w]), &device);
        let py = Tensor::<3>::from_data(TensorData::new(py, [1, 1, h * w]), &device);
        let ex = p.clone().mul(px).sum_dim(2); // [b, c, 1]
        let ey = p.mul(py).sum_dim(2);
        Tensor::cat(vec![ex, ey], 2).reshape([b, 2 * c])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::{tensor, values};

    #[test]
    fn a_single_bright_pixel_gives_its_coordinates() {
        let device = Device::flex();
        let (h, w) = (5, 9);
        let mut img = vec![0.0f32; 2 * h * w];
        img[2 * w + 6] = 80.0; // channel 0: row 2, col 6
        img[h * w + 4 * w] = 80.0; // channel 1: row 4, col 0
        let x = tensor(img, [1, 2, h, w], &device).expect("tensor");
        let layer = SpatialSoftArgmaxConfig::new().init(&device);
        let out = values(layer.forward(x)).expect("values");
        let expect = [-1.0 + 2.0 * 6.0 / 8.0, 0.0, -1.0, 1.0];
        for (o, e) in out.iter().zip(expect) {
            assert!((o - e).abs() < 1e-4, "{out:?} vs {expect:?}");
        }
    }

    #[test]
    fn gradients_reach_inputs_and_temperature() {
        let device = Device::flex().autodiff();
        let x = Tensor::<4>::random([2, 3, 4, 6], burn::tensor::Distribution::Default, &device)
            .require_grad();
        let layer = SpatialSoftArgmaxConfig::new()
            .with_learn_temperature(true)
            .init(&device);
        let y = layer.forward(x.clone());
        // Weight the coordinates so that the loss depends on where the mass is.
        let wts = Tensor::<2>::random([2, 6], burn::tensor::Distribution::Default, &device);
        let grads = y.mul(wts).sum().backward();
        let gx = x.grad(&grads).expect("input gradient");
        let gx = values(gx).expect("values");
        assert!(gx.iter().any(|g| g.abs() > 1e-6));
        let t = layer.log_temperature.as_ref().expect("learned temperature");
        let gt = values(t.val().grad(&grads).expect("temperature gradient")).expect("values");
        assert!(gt[0].is_finite() && gt[0].abs() > 0.0);
    }
}
