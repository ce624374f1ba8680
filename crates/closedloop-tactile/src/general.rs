//! The general regrasping policy (thesis Sec. 4.4.3, 4.5.3): a network with one hidden
//! layer of tanh units, a(x) = 2 / (1 + e^(−2x)) − 1, and linear outputs, fitted to the
//! individual policies' grasp corrections (the "transfer" set) by mean-squared error with
//! Levenberg–Marquardt (Hagan & Menhaj 1994) and early stopping on a validation split.
//! With 20 inputs, 20 hidden units and 6 outputs it has 546 parameters, as in the thesis.
//!
//! Each LM step solves (JᵀJ + μI) δ = Jᵀe over all parameters, J the Jacobian of every
//! output of every training example; a step that lowers the training error is kept and μ
//! shrinks ×0.1, otherwise μ grows ×10 and the step is retried (MATLAB trainlm's defaults,
//! which the thesis' setting suggests). Training stops when the validation error has not
//! improved for `patience` epochs and the best-validation parameters are returned. Inputs
//! and targets are standardised with the training split's statistics.
//!
//! Not here: the individual linear policies and REPS (`closedloop_traj::reps`), the
//! transfer set's collection.

use crate::TactileError;
use crate::moments::{column_moments, standardise};
use closedloop_core::seed::{Rng, rng_from_seed};
use nalgebra::{DMatrix, DVector};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Network size and Levenberg–Marquardt settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeneralPolicyConfig {
    /// Hidden tanh units.
    pub hidden: usize,
    /// LM epochs at most.
    pub max_epochs: usize,
    /// Initial damping μ.
    pub mu: f64,
    /// Largest damping before training gives up.
    pub mu_max: f64,
    /// Epochs without a validation improvement before stopping.
    pub patience: usize,
    /// Seed of the initial weights.
    pub seed: u64,
}

impl Default for GeneralPolicyConfig {
    fn default() -> Self {
        Self {
            hidden: 20,
            max_epochs: 1000,
            mu: 1e-3,
            mu_max: 1e10,
            patience: 6,
            seed: 0,
        }
    }
}

/// A trained network with its input and target standardisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeneralPolicy {
    inputs: usize,
    hidden: usize,
    outputs: usize,
    /// Parameters: W1 (hidden × inputs, row-major), b1, W2 (outputs × hidden), b2.
    theta: Vec<f64>,
    in_mean: Vec<f64>,
    in_scale: Vec<f64>,
    out_mean: Vec<f64>,
    out_scale: Vec<f64>,
}

/// What training did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LmHistory {
    /// Training MSE (standardised targets) after each epoch.
    pub train_mse: Vec<f64>,
    /// Validation MSE after each epoch.
    pub val_mse: Vec<f64>,
    /// The epoch whose parameters were kept (index into the histories).
    pub best_epoch: usize,
}

/// Inputs and targets of one split.
pub type Split<'a> = (&'a [Vec<f64>], &'a [Vec<f64>]);

impl GeneralPolicy {
    /// Parameter count: (inputs + 1) × hidden + (hidden + 1) × outputs.
    pub fn parameters(&self) -> usize {
        self.theta.len()
    }

    /// The grasp correction for input `x` (in the targets' units).
    pub fn act(&self, x: &[f64]) -> Result<Vec<f64>, TactileError> {
        if x.len() != self.inputs {
            return Err(TactileError::Shape(format!(
                "the policy takes {} inputs; got {}",
                self.inputs,
                x.len()
            )));
        }
        let z = standardise(x, &self.in_mean, &self.in_scale);
        let (y, _) = self.forward(&self.theta, &z);
        Ok((0..self.outputs)
            .map(|k| y[k] * self.out_scale[k] + self.out_mean[k])
            .collect())
    }

    /// Trains on `train`, early-stopping on `val`.
    pub fn fit(
        train: Split<'_>,
        val: Split<'_>,
        cfg: &GeneralPolicyConfig,
    ) -> Result<(Self, LmHistory), TactileError> {
        let (inputs, outputs) = shapes(train)?;
        if shapes(val)? != (inputs, outputs) {
            return Err(TactileError::Shape(
                "the validation split's inputs or targets differ in length from the training split's"
                    .into(),
            ));
        }
        if cfg.hidden == 0 || cfg.patience == 0 {
            return Err(TactileError::Config(
                "hidden units and patience must be ≥ 1".into(),
            ));
        }
        let (in_mean, in_scale) = column_moments(train.0);
        let (out_mean, out_scale) = column_moments(train.1);
        let mut net = Self {
            inputs,
            hidden: cfg.hidden,
            outputs,
            theta: Vec::new(),
            in_mean,
            in_scale,
            out_mean,
            out_scale,
        };
        net.theta = initial(inputs, cfg.hidden, outputs, &mut rng_from_seed(cfg.seed));
        let tr = net.standardised(train);
        let va = net.standardised(val);
        let mut mu = cfg.mu;
        let mut err = net.mse(&net.theta, &tr);
        let mut best = (net.mse(&net.theta, &va), net.theta.clone(), 0);
        let mut history = LmHistory {
            train_mse: vec![err],
            val_mse: vec![best.0],
            best_epoch: 0,
        };
        let mut since_best = 0;
        for epoch in 1..=cfg.max_epochs {
            let (jtj, jte) = net.normal_equations(&tr);
            let mut stepped = false;
            while mu <= cfg.mu_max {
                let a = &jtj + DMatrix::identity(jtj.nrows(), jtj.ncols()) * mu;
                if let Some(delta) = a.cholesky().map(|c| c.solve(&jte)) {
                    let cand: Vec<f64> = net
                        .theta
                        .iter()
                        .zip(delta.iter())
                        .map(|(t, d)| t + d)
                        .collect();
                    let e = net.mse(&cand, &tr);
                    if e < err {
                        net.theta = cand;
                        err = e;
                        mu *= 0.1;
                        stepped = true;
                        break;
                    }
                }
                mu *= 10.0;
            }
            if !stepped {
                break;
            }
            let v = net.mse(&net.theta, &va);
            history.train_mse.push(err);
            history.val_mse.push(v);
            if v < best.0 {
                best = (v, net.theta.clone(), epoch);
                since_best = 0;
            } else {
                since_best += 1;
                if since_best >= cfg.patience {
                    break;
                }
            }
        }
        net.theta = best.1;
        history.best_epoch = best.2;
        Ok((net, history))
    }

    /// Standardised copies of a split.
    fn standardised(&self, (x, y): Split<'_>) -> Vec<(Vec<f64>, Vec<f64>)> {
        x.iter()
            .zip(y)
            .map(|(a, b)| {
                (
                    standardise(a, &self.in_mean, &self.in_scale),
                    standardise(b, &self.out_mean, &self.out_scale),
                )
            })
            .collect()
    }

    /// Outputs and hidden activations for standardised input `z` under `theta`.
    fn forward(&self, theta: &[f64], z: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (ni, nh, no) = (self.inputs, self.hidden, self.outputs);
        let (w1, rest) = theta.split_at(nh * ni);
        let (b1, rest) = rest.split_at(nh);
        let (w2, b2) = rest.split_at(no * nh);
        let a: Vec<f64> = (0..nh)
            .map(|j| (b1[j] + (0..ni).map(|i| w1[j * ni + i] * z[i]).sum::<f64>()).tanh())
            .collect();
        let y = (0..no)
            .map(|k| b2[k] + (0..nh).map(|j| w2[k * nh + j] * a[j]).sum::<f64>())
            .collect();
        (y, a)
    }

    fn mse(&self, theta: &[f64], data: &[(Vec<f64>, Vec<f64>)]) -> f64 {
        let mut s = 0.0;
        for (z, t) in data {
            let (y, _) = self.forward(theta, z);
            s += y.iter().zip(t).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
        }
        s / (data.len() * self.outputs).max(1) as f64
    }

    /// JᵀJ and Jᵀe over all outputs of all examples, J = ∂y/∂θ and e = target − y.
    fn normal_equations(&self, data: &[(Vec<f64>, Vec<f64>)]) -> (DMatrix<f64>, DVector<f64>) {
        let (ni, nh, no) = (self.inputs, self.hidden, self.outputs);
        let p = self.theta.len();
        let rows = data.len() * no;
        let mut j = DMatrix::zeros(rows, p);
        let mut e = DVector::zeros(rows);
        let w2 = &self.theta[nh * ni + nh..nh * ni + nh + no * nh];
        for (n, (z, t)) in data.iter().enumerate() {
            let (y, a) = self.forward(&self.theta, z);
            for k in 0..no {
                let r = n * no + k;
                e[r] = t[k] - y[k];
                for h in 0..nh {
                    let g = w2[k * nh + h] * (1.0 - a[h] * a[h]);
                    for i in 0..ni {
                        j[(r, h * ni + i)] = g * z[i];
                    }
                    j[(r, nh * ni + h)] = g;
                    j[(r, nh * ni + nh + k * nh + h)] = a[h];
                }
                j[(r, nh * ni + nh + no * nh + k)] = 1.0;
            }
        }
        (j.tr_mul(&j), j.tr_mul(&e))
    }
}

/// Input and target lengths of a split, after checking it.
fn shapes((x, y): Split<'_>) -> Result<(usize, usize), TactileError> {
    if x.is_empty() || x.len() != y.len() {
        return Err(TactileError::Shape(format!(
            "{} inputs with {} targets",
            x.len(),
            y.len()
        )));
    }
    let (ni, no) = (x[0].len(), y[0].len());
    if ni == 0 || no == 0 || x.iter().any(|r| r.len() != ni) || y.iter().any(|r| r.len() != no) {
        return Err(TactileError::Shape(
            "ragged or empty inputs or targets".into(),
        ));
    }
    Ok((ni, no))
}

/// Glorot-uniform weights, zero biases.
fn initial(ni: usize, nh: usize, no: usize, rng: &mut Rng) -> Vec<f64> {
    let mut draw = |fan_in: usize, fan_out: usize, n: usize| -> Vec<f64> {
        let lim = (6.0 / (fan_in + fan_out) as f64).sqrt();
        (0..n)
            .map(|_| rng.random_range(-lim..lim))
            .collect::<Vec<f64>>()
    };
    let mut theta = draw(ni, nh, nh * ni);
    theta.extend(vec![0.0; nh]);
    theta.extend(draw(nh, no, no * nh));
    theta.extend(vec![0.0; no]);
    theta
}

#[cfg(test)]
#[path = "general_tests.rs"]
mod tests;
