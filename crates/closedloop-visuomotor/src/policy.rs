//! The visuomotor global policy of PI-GPS (thesis Fig. 2.2, Sec. 2.4): torques from the
//! current frame's feature points, the first frame's feature points and the robot state,
//! through the visuomotor net's fully connected head. With the trunk frozen the points are
//! part of [`crate::VisualEnv`]'s observation, so the policy is a `GlobalPolicy` over that
//! vector that reads only [`PolicyInputs`] — the object's pose is in the vector (the costs
//! need it) but never reaches the network.
//!
//! `fit` is weighted regression with Adam, warm-started from the current weights, on inputs
//! and targets standardised with statistics fixed at the first fit ([`crate::scaling`]); the
//! learning rate is settable between phases (Sec. 2.5.3 lowers it for global sampling).
//! The stored form is the whole net under PyTorch names (trunk included), so a checkpoint
//! maps images and state to torques on its own.

use crate::VisuomotorError;
use crate::scaling::HeadScaling;
use crate::trunk::FrozenTrunk;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Int, Tensor, TensorData};
use closedloop_core::seed::rng_from_seed;
use closedloop_nets::convert::{matrix, rows, tensor, values};
use closedloop_nets::{Backend, NamedTensors, VisuomotorConfig, VisuomotorNet, named_tensors};
use closedloop_traj::policy::GlobalPolicy;
use nalgebra::{DMatrix, DVector};
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// Where the policy's inputs sit in the env's observation vector.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PolicyInputs {
    /// Robot-state dimensions, in the net's order.
    pub state: Vec<usize>,
    /// The current frame's feature points.
    pub points: Vec<usize>,
    /// The first frame's feature points.
    pub first_points: Vec<usize>,
}

impl PolicyInputs {
    /// Resolves the robot-state names and the `vision:` / `vision0:` points in `names`.
    pub fn resolve(
        names: &[String],
        state_names: &[String],
        points: usize,
    ) -> Result<Self, VisuomotorError> {
        let find = |n: &String| {
            names
                .iter()
                .position(|m| m == n)
                .ok_or_else(|| VisuomotorError::Mismatch(format!("the observation has no '{n}'")))
        };
        let all = |v: Vec<String>| v.iter().map(find).collect::<Result<Vec<_>, _>>();
        Ok(Self {
            state: all(state_names.to_vec())?,
            points: all(crate::visual_env::point_names("vision", points))?,
            first_points: all(crate::visual_env::point_names("vision0", points))?,
        })
    }

    fn pick(&self, which: &[usize], x: &[f64]) -> Vec<f64> {
        which.iter().map(|&i| x[i]).collect()
    }
}

/// Head-training settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HeadTrainConfig {
    /// Adam step size.
    pub learning_rate: f64,
    /// Passes over the samples per fit.
    pub epochs: usize,
    /// Minibatch size.
    pub batch: usize,
}

impl Default for HeadTrainConfig {
    fn default() -> Self {
        Self {
            learning_rate: 5e-3,
            epochs: 20,
            batch: 128,
        }
    }
}

/// The visuomotor policy: net (frozen trunk), input map, Σ_π.
#[derive(Debug, Clone)]
pub struct VisionPolicy {
    pub(crate) net: VisuomotorNet,
    pub(crate) inference: VisuomotorNet,
    pub(crate) config: VisuomotorConfig,
    /// Head training settings.
    pub train: HeadTrainConfig,
    pub(crate) inputs: PolicyInputs,
    pub(crate) dx: usize,
    pub(crate) cov: DMatrix<f64>,
    pub(crate) scaling: Option<HeadScaling>,
}

fn train_device() -> Device {
    Backend::Flex
        .train_device()
        .unwrap_or_else(|_| Device::flex().autodiff())
}

impl VisionPolicy {
    /// A policy with `trunk`'s weights (and freshly initialised heads) over observations of
    /// width `dx`, with Σ_π = `variance`·I.
    pub fn new(
        trunk: &FrozenTrunk,
        inputs: PolicyInputs,
        dx: usize,
        train: HeadTrainConfig,
        variance: f64,
    ) -> Result<Self, VisuomotorError> {
        let config = trunk.config().clone();
        if inputs.state.len() != config.state_dim || inputs.points.len() != config.feature_points()
        {
            return Err(VisuomotorError::Config(format!(
                "the net takes {} state values and {} points, the inputs give {} and {}",
                config.state_dim,
                config.feature_points(),
                inputs.state.len(),
                inputs.points.len()
            )));
        }
        let tensors = named_tensors(trunk.net())?;
        Self::from_tensors(
            config,
            train,
            inputs,
            dx,
            DMatrix::identity(config_du(trunk), config_du(trunk)) * variance,
            &tensors,
        )
    }

    pub(crate) fn from_tensors(
        config: VisuomotorConfig,
        train: HeadTrainConfig,
        inputs: PolicyInputs,
        dx: usize,
        cov: DMatrix<f64>,
        tensors: &NamedTensors,
    ) -> Result<Self, VisuomotorError> {
        let device = train_device();
        let net = closedloop_nets::device::try_seeded(&device, 0, || config.init(&device))?;
        let net = closedloop_nets::load_named(net, tensors)?.freeze_trunk();
        Ok(Self {
            inference: net.valid(),
            net,
            config,
            train,
            inputs,
            dx,
            cov,
            scaling: None,
        })
    }

    /// The whole net's parameters under PyTorch names (trunk + heads).
    pub fn named_tensors(&self) -> Result<NamedTensors, VisuomotorError> {
        Ok(named_tensors(&self.inference)?)
    }

    /// The `config.json` of an exported policy checkpoint: kind `visuomotor-policy`, the
    /// architecture, the observation names the inputs are read from, and Σ_π.
    pub fn checkpoint_config(&self, observation_names: &[String]) -> serde_json::Value {
        let names = |v: &[usize]| -> Vec<String> {
            v.iter()
                .map(|&i| observation_names.get(i).cloned().unwrap_or_default())
                .collect()
        };
        let np = self.config.feature_points();
        let (sd, du) = (self.config.state_dim, self.cov.nrows());
        let mut widths = vec![self.config.policy_input()];
        widths.extend(self.config.hidden.iter().copied());
        widths.push(du);
        let layers: Vec<serde_json::Value> = widths
            .windows(2)
            .enumerate()
            .map(|(k, w)| {
                serde_json::json!({
                    "name": format!("policy.{k}"), "in": w[0], "out": w[1],
                    "activation": if k + 2 < widths.len() { "relu" } else { "none" },
                })
            })
            .collect();
        serde_json::json!({
            "kind": "visuomotor-policy",
            "architecture": self.config,
            "head": {
                "layers": layers,
                "layout": "nn.Linear: weight [out, in], y = x W^T + b",
            },
            "input_layout": {
                "order": ["points", "first_points", "state"],
                "sizes": [np, np, sd],
                "total": np + np + sd,
                "points": format!(
                    "spatial soft-argmax of the current frame: {} maps as (x_0, y_0, x_1, y_1, ...), \
                     in [-1, 1], x left to right, y top to bottom", np / 2
                ),
                "first_points": "the same points, of the episode's first frame",
                "state": names(&self.inputs.state),
            },
            "inputs": {
                "state": names(&self.inputs.state),
                "points": "feature points of the current frame (from the trunk)",
                "first_points": "feature points of the episode's first frame",
            },
            "covariance": self.cov.iter().collect::<Vec<_>>(),
            "scaling": self.scaling,
            "scaling_note": "inputs (points, first points, state) and outputs are standardised: \
                             net input = (x - shift) / scale, action = net output * scale + shift",
            "image": "RGB, channel-first, values in [0, 1]",
        })
    }

    /// The net's config.
    pub fn config(&self) -> &VisuomotorConfig {
        &self.config
    }

    /// The input map.
    pub fn inputs(&self) -> &PolicyInputs {
        &self.inputs
    }

    /// The head's three inputs of each observation, in original units.
    fn split(&self, xs: &[&[f64]]) -> [Vec<Vec<f64>>; 3] {
        let i = &self.inputs;
        [
            xs.iter().map(|x| i.pick(&i.points, x)).collect(),
            xs.iter().map(|x| i.pick(&i.first_points, x)).collect(),
            xs.iter().map(|x| i.pick(&i.state, x)).collect(),
        ]
    }

    /// The inputs standardised (identity before the first fit).
    fn scaled(&self, raw: [Vec<Vec<f64>>; 3]) -> [Vec<Vec<f64>>; 3] {
        match &self.scaling {
            None => raw,
            Some(sc) => {
                let f = |k: usize, rows: Vec<Vec<f64>>| -> Vec<Vec<f64>> {
                    rows.iter().map(|r| sc.inputs[k].apply(r)).collect()
                };
                let [a, b, c] = raw;
                [f(0, a), f(1, b), f(2, c)]
            }
        }
    }

    /// Mean actions of many observations at once.
    pub fn mean_batch(&self, xs: &[&[f64]]) -> Result<Vec<Vec<f64>>, VisuomotorError> {
        let device = Device::flex();
        let [p, p0, s] = self.scaled(self.split(xs));
        let np = self.config.feature_points();
        let out = rows(self.inference.policy_from_points(
            matrix(&p, np, &device)?,
            matrix(&p0, np, &device)?,
            matrix(&s, self.config.state_dim, &device)?,
        ))?;
        Ok(match &self.scaling {
            None => out,
            Some(sc) => out.iter().map(|r| sc.targets.invert(r)).collect(),
        })
    }
}

fn config_du(trunk: &FrozenTrunk) -> usize {
    trunk.config().action_dim
}

impl GlobalPolicy for VisionPolicy {
    fn dx(&self) -> usize {
        self.dx
    }
    fn du(&self) -> usize {
        self.config.action_dim
    }
    fn mean(&self, x: &[f64]) -> Vec<f64> {
        match self.mean_batch(&[x]) {
            Ok(mut r) => r.remove(0),
            Err(_) => vec![f64::NAN; self.du()],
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
        let n = x.len();
        if n == 0 {
            return 0.0;
        }
        let device = train_device();
        let xs: Vec<&[f64]> = x.iter().map(|v| v.as_slice()).collect();
        let raw = self.split(&xs);
        let ys: Vec<Vec<f64>> = targets.iter().map(|v| v.as_slice().to_vec()).collect();
        if self.scaling.is_none() {
            self.scaling = Some(HeadScaling::fit(&raw, &ys));
        }
        let [p, p0, s] = self.scaled(raw);
        let ys: Vec<Vec<f64>> = match &self.scaling {
            Some(sc) => ys.iter().map(|y| sc.targets.apply(y)).collect(),
            None => ys,
        };
        let wsum = weights.iter().sum::<f64>().max(1e-300);
        let w: Vec<f32> = weights
            .iter()
            .map(|w| (w * n as f64 / wsum) as f32)
            .collect();
        let (np, ns, du) = (
            self.config.feature_points(),
            self.config.state_dim,
            self.du(),
        );
        let (Ok(pt), Ok(p0t), Ok(st), Ok(yt), Ok(wt)) = (
            matrix(&p, np, &device),
            matrix(&p0, np, &device),
            matrix(&s, ns, &device),
            matrix(&ys, du, &device),
            tensor(w, [n], &device),
        ) else {
            return f64::NAN;
        };
        let mut optim = AdamConfig::new().init();
        let mut rng = rng_from_seed(seed);
        let mut order: Vec<usize> = (0..n).collect();
        let mut net = self.net.clone();
        // Per-dimension weights of the squared error: ones for training on standardised
        // targets; the targets' variances to report the error in their own units.
        let variances: Vec<f32> = match &self.scaling {
            Some(sc) => sc.targets.scale.iter().map(|v| (v * v) as f32).collect(),
            None => vec![1.0; du],
        };
        let (Ok(ones), Ok(units)) = (
            tensor(vec![1.0f32; du], [1, du], &device),
            tensor(variances, [1, du], &device),
        ) else {
            return f64::NAN;
        };
        let loss_of = |net: &VisuomotorNet, idx: Option<Tensor<1, Int>>, dims: &Tensor<2>| {
            let sel = |t: &Tensor<2>| match &idx {
                Some(i) => t.clone().select(0, i.clone()),
                None => t.clone(),
            };
            let err = ((net.policy_from_points(sel(&pt), sel(&p0t), sel(&st)) - sel(&yt)).square()
                * dims.clone())
            .sum_dim(1);
            let m = err.dims()[0];
            let wv = match &idx {
                Some(i) => wt.clone().select(0, i.clone()),
                None => wt.clone(),
            };
            err.reshape([m]).mul(wv).mean()
        };
        for _ in 0..self.train.epochs {
            order.shuffle(&mut rng);
            for chunk in order.chunks(self.train.batch.max(1)) {
                let idx: Vec<i64> = chunk.iter().map(|&i| i as i64).collect();
                let idx = Tensor::<1, Int>::from_data(TensorData::new(idx, [chunk.len()]), &device);
                let loss = loss_of(&net, Some(idx), &ones);
                let grads = GradientsParams::from_grads(loss.backward(), &net);
                net = optim.step(self.train.learning_rate, net, grads);
            }
        }
        // The weighted mean squared error in the targets' own units.
        let final_loss = loss_of(&net, None, &units);
        let mse = values(final_loss.detach()).map_or(f64::NAN, |v| f64::from(v[0]) / du as f64);
        if mse.is_finite() {
            self.inference = net.valid();
            self.net = net;
        }
        mse
    }
}
