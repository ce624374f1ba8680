//! One TRPO policy step (Schulman et al. 2015, Sec. 6 and Appendix C): the surrogate's
//! gradient g, the natural direction x ≈ F⁻¹g by conjugate gradient, the step
//! √(2δ / xᵀFx)·x, and a backtracking line search that accepts the first fraction whose
//! mean KL is within 1.5 δ and whose surrogate improved.
//!
//! Fisher-vector products use the Gaussian policy's exact Fisher, F = E_s[J_μᵀ Σ⁻¹ J_μ]
//! for the mean network's parameters and 2·I for the log standard deviations: J_μ v by a
//! central difference of the mean network along v, J_μᵀ w by back-propagation.

use super::cg::conjugate_gradient;
use super::flat;
use burn::module::Module;
use burn::tensor::Tensor;
use closedloop_nets::GaussianPolicy;
use closedloop_nets::convert::{tensor, values};

/// What the step did.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct StepStats {
    /// Surrogate improvement of the accepted step (0 when rejected).
    pub improvement: f64,
    /// Mean KL(π_old ‖ π_new) of the accepted step.
    pub kl: f64,
    /// Fraction of the full step taken (0: every candidate rejected).
    pub step_fraction: f64,
}

/// The data of a step: states, actions, advantages and the old policy's outputs.
pub struct StepData {
    /// Normalised observations `[n, obs]`.
    pub obs: Tensor<2>,
    /// Actions `[n, act]`.
    pub actions: Tensor<2>,
    /// Normalised advantages `[n]`.
    pub advantages: Tensor<1>,
    /// log π_old(a|s) `[n]`.
    pub old_log_probs: Tensor<1>,
}

fn scalar(t: Tensor<1>) -> f64 {
    values(t).map_or(f64::NAN, |v| f64::from(v[0]))
}

fn surrogate(p: &GaussianPolicy, d: &StepData) -> Tensor<1> {
    (p.log_prob(d.obs.clone(), d.actions.clone()) - d.old_log_probs.clone())
        .exp()
        .mul(d.advantages.clone())
        .mean()
}

/// Mean over states of KL(N(μ0, σ0²) ‖ N(μ, σ²)), summed over action dimensions.
fn mean_kl(p: &GaussianPolicy, obs: &Tensor<2>, mu0: &Tensor<2>, ls0: &Tensor<1>) -> f64 {
    let [_, a] = mu0.dims();
    let mu = p.forward(obs.clone());
    let ls = p.log_std.val().reshape([1, a]);
    let ls0 = ls0.clone().reshape([1, a]);
    let var = ls.clone().mul_scalar(2.0).exp();
    let per = (ls0.clone().mul_scalar(2.0).exp() + (mu0.clone() - mu).square())
        .div(var.mul_scalar(2.0))
        + ls
        - ls0
        - 0.5;
    scalar(per.sum_dim(1).mean().reshape([1]))
}

/// Takes one step from `policy` (on an autodiff device); returns the new policy.
pub fn policy_step(
    policy: GaussianPolicy,
    d: &StepData,
    max_kl: f64,
    damping: f64,
    cg_iterations: usize,
    line_search_steps: usize,
) -> (GaussianPolicy, StepStats) {
    let device = d.obs.device();
    let theta0 = flat::params(&policy);
    let surr = surrogate(&policy, d);
    let surr0 = scalar(surr.clone().detach());
    let g: Vec<f64> = flat::grads(&policy, &surr.backward())
        .into_iter()
        .map(f64::from)
        .collect();
    let [n, a] = d.actions.dims();
    let mu0 = policy.forward(d.obs.clone()).detach();
    let ls0 = policy.log_std.val().detach();
    let inv_var: Vec<f32> = values(ls0.clone())
        .unwrap_or_default()
        .iter()
        .map(|l| (-2.0 * l).exp())
        .collect();
    let n_mean = theta0.len() - a; // log_std is the policy's last parameter
    let fvp = |v: &[f64]| -> Vec<f64> {
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
        let eps = 1e-2 / norm;
        let shifted = |sign: f64| {
            let p: Vec<f32> = theta0
                .iter()
                .zip(v)
                .map(|(t, x)| (f64::from(*t) + sign * eps * x) as f32)
                .collect();
            flat::set_params(policy.clone(), &p)
                .forward(d.obs.clone())
                .detach()
        };
        let jv = (shifted(1.0) - shifted(-1.0)).div_scalar(2.0 * eps);
        let iv = tensor(inv_var.clone(), [1, a], &device).unwrap_or_else(|_| jv.ones_like());
        let w = jv.mul(iv).div_scalar(n as f64);
        let jt_w = flat::grads(
            &policy,
            &policy.forward(d.obs.clone()).mul(w).sum().backward(),
        );
        (0..v.len())
            .map(|i| {
                let fisher = if i < n_mean {
                    f64::from(jt_w[i])
                } else {
                    2.0 * v[i]
                };
                fisher + damping * v[i]
            })
            .collect()
    };
    let x = conjugate_gradient(fvp, &g, cg_iterations, 1e-10);
    let fx = fvp(&x);
    let xfx: f64 = x.iter().zip(&fx).map(|(a, b)| a * b).sum();
    if !(xfx > 0.0 && xfx.is_finite()) {
        return (policy, StepStats::default());
    }
    let scale = (2.0 * max_kl / xfx).sqrt();
    let obs_inner = d.obs.clone().inner();
    let inner = StepData {
        obs: obs_inner.clone(),
        actions: d.actions.clone().inner(),
        advantages: d.advantages.clone().inner(),
        old_log_probs: d.old_log_probs.clone().inner(),
    };
    let (mu0i, ls0i) = (mu0.inner(), ls0.inner());
    let mut frac = 1.0;
    for _ in 0..line_search_steps {
        let p: Vec<f32> = theta0
            .iter()
            .zip(&x)
            .map(|(t, xi)| (f64::from(*t) + frac * scale * xi) as f32)
            .collect();
        let candidate = flat::set_params(policy.clone(), &p);
        let eval = candidate.valid();
        let kl = mean_kl(&eval, &obs_inner, &mu0i, &ls0i);
        let improvement = scalar(surrogate(&eval, &inner)) - surr0;
        if kl.is_finite() && kl <= 1.5 * max_kl && improvement > 0.0 {
            return (
                candidate,
                StepStats {
                    improvement,
                    kl,
                    step_fraction: frac,
                },
            );
        }
        frac *= 0.5;
    }
    (policy, StepStats::default())
}
