//! A neural global policy for MDGPS / global policy sampling (thesis Sec. 2.3, 3.5): an MLP
//! mean π(x) trained by weighted regression onto the local controllers' actions with Adam,
//! plus the Gaussian exploration covariance Σ_π the trajectory optimisers use. It implements
//! closedloop-traj's `GlobalPolicy`, so the trainer linearises it like the linear policy.
//!
//! Inputs are standardised with the mean and standard deviation of the first fit's states
//! (fixed afterwards, so refits change only the weights). The state is serialisable (config,
//! PyTorch-named tensors, Σ_π, input statistics) for resumable runs.

use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Int, Tensor, TensorData};
use closedloop_core::seed::rng_from_seed;
use closedloop_nets::convert::{matrix, tensor, values};
use closedloop_nets::device::seeded;
use closedloop_nets::{
    Activation, Backend, Mlp, MlpConfig, NamedTensors, load_named, named_tensors,
};
use closedloop_traj::policy::GlobalPolicy;
use nalgebra::{DMatrix, DVector};
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// Settings of [`MlpGlobalPolicy`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MlpGlobalConfig {
    /// Hidden widths (the thesis' reacher / door policies: two layers).
    pub hidden: Vec<usize>,
    /// Hidden nonlinearity.
    pub activation: Activation,
    /// Adam step size.
    pub learning_rate: f64,
    /// Passes over the samples per fit.
    pub epochs: usize,
    /// Minibatch size.
    pub batch: usize,
    /// Seed of the initial weights.
    pub seed: u64,
}

impl Default for MlpGlobalConfig {
    fn default() -> Self {
        Self {
            hidden: vec![64, 64],
            activation: Activation::Relu,
            learning_rate: 1e-3,
            epochs: 20,
            batch: 64,
            seed: 0,
        }
    }
}

/// MLP mean + Σ_π.
#[derive(Debug, Clone)]
pub struct MlpGlobalPolicy {
    config: MlpGlobalConfig,
    dx: usize,
    du: usize,
    net: Mlp,
    inference: Mlp,
    cov: DMatrix<f64>,
    x_mean: Vec<f64>,
    x_std: Vec<f64>,
}

/// The serialised form.
#[derive(Serialize, Deserialize)]
struct Stored {
    config: MlpGlobalConfig,
    dx: usize,
    du: usize,
    tensors: NamedTensors,
    cov: DMatrix<f64>,
    x_mean: Vec<f64>,
    x_std: Vec<f64>,
}

fn train_device() -> Device {
    // The flex backend always exists, so neither call can fail.
    Backend::Flex
        .train_device()
        .unwrap_or_else(|_| Device::flex().autodiff())
}

impl MlpGlobalPolicy {
    /// A policy for `dx` states and `du` actions with Σ_π = `variance`·I.
    pub fn new(config: MlpGlobalConfig, dx: usize, du: usize, variance: f64) -> Self {
        let device = train_device();
        let net = seeded(&device, config.seed, || {
            MlpConfig::new(dx, config.hidden.clone(), du)
                .with_activation(config.activation)
                .init(&device)
                .scale_output(0.01)
        });
        Self {
            inference: net.valid(),
            net,
            config,
            dx,
            du,
            cov: DMatrix::identity(du, du) * variance,
            x_mean: vec![0.0; dx],
            x_std: vec![1.0; dx],
        }
    }

    fn standardise(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.x_mean.iter().zip(&self.x_std))
            .map(|(v, (m, s))| (v - m) / s)
            .collect()
    }

    /// Sets the Adam step size of the next fits (the thesis lowers it after initialisation,
    /// Sec. 2.5.3).
    pub fn set_learning_rate(&mut self, learning_rate: f64) {
        self.config.learning_rate = learning_rate;
    }

    /// The net's parameters under PyTorch-style names (`layers.{k}.weight|bias`).
    pub fn named_tensors(&self) -> NamedTensors {
        named_tensors(&self.inference).unwrap_or_default()
    }
}

impl GlobalPolicy for MlpGlobalPolicy {
    fn dx(&self) -> usize {
        self.dx
    }
    fn du(&self) -> usize {
        self.du
    }
    fn mean(&self, x: &[f64]) -> Vec<f64> {
        let device = Device::flex();
        let input = matrix(&[self.standardise(x)], self.dx, &device);
        match input.map(|t| closedloop_nets::convert::rows(self.inference.forward(t))) {
            Ok(Ok(mut r)) => r.remove(0),
            _ => vec![f64::NAN; self.du],
        }
    }
    fn covariance(&self) -> &DMatrix<f64> {
        &self.cov
    }
    fn set_covariance(&mut self, cov: DMatrix<f64>) {
        self.cov = cov;
    }
    fn fit(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        weights: &[f64],
        seed: u64,
    ) -> f64 {
        let du = self.du;
        let precisions: Vec<DMatrix<f64>> = weights
            .iter()
            .map(|w| DMatrix::identity(du, du) * *w)
            .collect();
        self.train(x, targets, &precisions, seed)
    }
    fn fit_precision(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        precisions: &[DMatrix<f64>],
        seed: u64,
    ) -> f64 {
        self.train(x, targets, precisions, seed)
    }
}

impl MlpGlobalPolicy {
    /// Adam on the mean of (π(x_i) − y_i)ᵀ P_i (π(x_i) − y_i) over minibatches, the P_i
    /// scaled so that their mean tr(P)/du is 1 (the step size then means the same for any
    /// precision scale); returns that loss over all samples divided by du.
    fn train(
        &mut self,
        x: &[DVector<f64>],
        targets: &[DVector<f64>],
        precisions: &[DMatrix<f64>],
        seed: u64,
    ) -> f64 {
        let n = x.len();
        let du = self.du;
        if n == 0 {
            return 0.0;
        }
        if self.x_mean.iter().all(|m| *m == 0.0) && self.x_std.iter().all(|s| *s == 1.0) {
            for d in 0..self.dx {
                let m = x.iter().map(|v| v[d]).sum::<f64>() / n as f64;
                let v = x.iter().map(|v| (v[d] - m).powi(2)).sum::<f64>() / n as f64;
                self.x_mean[d] = m;
                self.x_std[d] = v.sqrt().max(1e-6);
            }
        }
        let device = train_device();
        let rows: Vec<Vec<f64>> = x.iter().map(|v| self.standardise(v.as_slice())).collect();
        let ys: Vec<Vec<f64>> = targets.iter().map(|v| v.as_slice().to_vec()).collect();
        let scale = precisions.iter().map(|p| p.trace()).sum::<f64>() / (n * du) as f64;
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        // Row-major P_i[j][k], one du × du block per sample.
        let p: Vec<f32> = precisions
            .iter()
            .flat_map(|m| {
                (0..du).flat_map(move |j| (0..du).map(move |k| (m[(j, k)] / scale) as f32))
            })
            .collect();
        let (Ok(xt), Ok(yt), Ok(pt)) = (
            matrix(&rows, self.dx, &device),
            matrix(&ys, du, &device),
            tensor(p, [n, du, du], &device),
        ) else {
            return f64::NAN;
        };
        // e [B, du], P [B, du, du] -> eᵀ P e [B].
        let quad = |e: Tensor<2>, p: Tensor<3>, b: usize| -> Tensor<1> {
            (e.clone().reshape([b, du, 1]) * p)
                .sum_dim(1)
                .reshape([b, du])
                .mul(e)
                .sum_dim(1)
                .reshape([b])
        };
        let mut optim = AdamConfig::new().init();
        let mut rng = rng_from_seed(seed);
        let mut order: Vec<usize> = (0..n).collect();
        let mut net = self.net.clone();
        for _ in 0..self.config.epochs {
            order.shuffle(&mut rng);
            for chunk in order.chunks(self.config.batch.max(1)) {
                let idx: Vec<i64> = chunk.iter().map(|&i| i as i64).collect();
                let idx = Tensor::<1, Int>::from_data(TensorData::new(idx, [chunk.len()]), &device);
                let e = net.forward(xt.clone().select(0, idx.clone()))
                    - yt.clone().select(0, idx.clone());
                let loss = quad(e, pt.clone().select(0, idx), chunk.len()).mean();
                let grads = GradientsParams::from_grads(loss.backward(), &net);
                net = optim.step(self.config.learning_rate, net, grads);
            }
        }
        let final_err = quad(net.forward(xt) - yt, pt, n).mean();
        let mse = values(final_err.detach()).map_or(f64::NAN, |v| f64::from(v[0]) / du as f64);
        if mse.is_finite() {
            self.inference = net.valid();
            self.net = net;
        }
        mse
    }
}

impl Serialize for MlpGlobalPolicy {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Stored {
            config: self.config.clone(),
            dx: self.dx,
            du: self.du,
            tensors: self.named_tensors(),
            cov: self.cov.clone(),
            x_mean: self.x_mean.clone(),
            x_std: self.x_std.clone(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for MlpGlobalPolicy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let st = Stored::deserialize(d)?;
        let mut p = Self::new(st.config, st.dx, st.du, 1.0);
        p.net = load_named(p.net, &st.tensors).map_err(serde::de::Error::custom)?;
        p.inference = p.net.valid();
        p.cov = st.cov;
        p.x_mean = st.x_mean;
        p.x_std = st.x_std;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_traj::policy::linearize;

    #[test]
    fn fits_a_nonlinear_map_and_round_trips_through_json() {
        let mut p = MlpGlobalPolicy::new(
            MlpGlobalConfig {
                epochs: 60,
                ..Default::default()
            },
            2,
            1,
            0.1,
        );
        let xs: Vec<DVector<f64>> = (0..200)
            .map(|i| {
                DVector::from_vec(vec![
                    (i % 20) as f64 / 10.0 - 1.0,
                    (i / 20) as f64 / 5.0 - 1.0,
                ])
            })
            .collect();
        let ys: Vec<DVector<f64>> = xs
            .iter()
            .map(|x| DVector::from_vec(vec![(2.0 * x[0]).sin() + x[1] * x[1]]))
            .collect();
        let w = vec![1.0; xs.len()];
        let first = p.fit(&xs, &ys, &w, 1);
        let second = p.fit(&xs, &ys, &w, 2);
        assert!(second < first && second < 0.05, "mse {first} -> {second}");
        let json = serde_json::to_string(&p).expect("json");
        let q: MlpGlobalPolicy = serde_json::from_str(&json).expect("back");
        assert_eq!(p.mean(&[0.3, -0.2]), q.mean(&[0.3, -0.2]));
        let lin = linearize(&q, &[DVector::from_vec(vec![0.3, -0.2])]);
        assert!(lin.horizon() == 1);
    }

    /// Two targets at the same state with crossed precisions: each output dimension ends
    /// at the precision-weighted mean of its targets (the full-matrix MDGPS loss), not at
    /// the plain mean 0.5 the uniform fit gives.
    #[test]
    fn the_precision_fit_weights_each_dimension_by_its_precision() {
        let mut p = MlpGlobalPolicy::new(
            MlpGlobalConfig {
                epochs: 400,
                batch: 2,
                ..Default::default()
            },
            1,
            2,
            0.1,
        );
        let x = vec![DVector::from_vec(vec![0.5]), DVector::from_vec(vec![0.5])];
        let y = vec![
            DVector::from_vec(vec![0.0, 0.0]),
            DVector::from_vec(vec![1.0, 1.0]),
        ];
        let prc = vec![
            DMatrix::from_diagonal(&DVector::from_vec(vec![9.0, 1.0])),
            DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 9.0])),
        ];
        p.fit_precision(&x, &y, &prc, 3);
        let u = p.mean(&[0.5]);
        assert!(
            (u[0] - 0.1).abs() < 0.02 && (u[1] - 0.9).abs() < 0.02,
            "{u:?}"
        );
    }
}
