//! Per-step linear-Gaussian regression of x_{t+1} on [x_t; u_t] from the joint Gaussian of
//! [x_t; u_t; x_{t+1}]: the empirical mean, and a covariance that blends the empirical one
//! with the NIW prior, Σ = (κΦ + NΣ̂ + Nκ/(N+κ)(μ̂−μ₀)(μ̂−μ₀)ᵀ)/(N+κ). Then
//! F = Σ_{y,z} Σ_{z,z}⁻¹, f = μ_y − F μ_z, Σ_dyn = Σ_yy − F Σ_zz Fᵀ (floored).

use super::prior::DynamicsPrior;
use crate::Samples;
use crate::spd::{cholesky_jitter, floor_eigenvalues, symmetrize};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Regression settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicsConfig {
    /// Ridge added to Σ_zz before inverting.
    pub regularization: f64,
    /// Floor of the dynamics noise's eigenvalues.
    pub min_noise: f64,
    /// Floor of the initial-state covariance's eigenvalues.
    pub min_x0_variance: f64,
}

impl Default for DynamicsConfig {
    fn default() -> Self {
        Self {
            regularization: 1e-6,
            min_noise: 1e-8,
            min_x0_variance: 1e-8,
        }
    }
}

/// Fitted TVLG dynamics over T steps plus the initial-state Gaussian.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearDynamics {
    /// F_t, dx×(dx+du).
    pub fm: Vec<DMatrix<f64>>,
    /// f_t, dx.
    pub fv: Vec<DVector<f64>>,
    /// Σ_t, dx×dx.
    pub noise: Vec<DMatrix<f64>>,
    /// Mean of x_0.
    pub x0_mean: DVector<f64>,
    /// Covariance of x_0.
    pub x0_cov: DMatrix<f64>,
}

impl LinearDynamics {
    /// Horizon T.
    pub fn horizon(&self) -> usize {
        self.fm.len()
    }
    /// State dimension.
    pub fn dx(&self) -> usize {
        self.x0_mean.len()
    }
    /// The predicted mean of x_{t+1}.
    pub fn predict(&self, t: usize, x: &DVector<f64>, u: &DVector<f64>) -> DVector<f64> {
        let dx = x.len();
        self.fm[t].columns(0, dx) * x + self.fm[t].columns(dx, u.len()) * u + &self.fv[t]
    }
}

/// Fits dynamics to `samples`, with `prior` if given (it should already contain them).
pub fn fit_dynamics(
    samples: &Samples,
    prior: Option<&DynamicsPrior>,
    cfg: &DynamicsConfig,
) -> LinearDynamics {
    let (n, t_max, dx, du) = (samples.len(), samples.horizon(), samples.dx(), samples.du());
    let dz = dx + du;
    let mut out = LinearDynamics {
        fm: Vec::with_capacity(t_max),
        fv: Vec::with_capacity(t_max),
        noise: Vec::with_capacity(t_max),
        x0_mean: DVector::zeros(dx),
        x0_cov: DMatrix::zeros(dx, dx),
    };
    let (m0, c0) = mean_cov(&samples.x.iter().map(|r| r[0].clone()).collect::<Vec<_>>());
    out.x0_mean = m0;
    out.x0_cov = floor_eigenvalues(&c0, cfg.min_x0_variance);
    let nf = n as f64;
    let priors = prior.and_then(|p| p.eval_steps(samples));
    for t in 0..t_max {
        let mut pts = DMatrix::zeros(dz + dx, n);
        for i in 0..n {
            let mut col = pts.column_mut(i);
            col.rows_mut(0, dx).copy_from(&samples.x[i][t]);
            col.rows_mut(dx, du).copy_from(&samples.u[i][t]);
            col.rows_mut(dz, dx).copy_from(&samples.x[i][t + 1]);
        }
        let mu = pts.column_mean();
        let mut centred = pts.clone();
        for mut c in centred.column_iter_mut() {
            c -= &mu;
        }
        let emp = &centred * centred.transpose() / nf;
        let sigma = match priors.as_ref().map(|p| p[t].clone()) {
            Some((mu0, phi, kappa)) => {
                let dm = &mu - mu0;
                (phi * kappa + &emp * nf + &dm * dm.transpose() * (nf * kappa / (nf + kappa)))
                    / (nf + kappa)
            }
            None => emp,
        };
        let sigma = symmetrize(&sigma);
        let szz = sigma.view((0, 0), (dz, dz)) + DMatrix::identity(dz, dz) * cfg.regularization;
        let syz = sigma.view((dz, 0), (dx, dz)).into_owned();
        let (chol, _) = cholesky_jitter(&szz);
        // F = Σ_yz Σ_zz⁻¹  ⇔  Σ_zz Fᵀ = Σ_zy.
        let fm = chol.solve(&syz.transpose()).transpose();
        let fv = mu.rows(dz, dx) - &fm * mu.rows(0, dz);
        let noise = sigma.view((dz, dz), (dx, dx)) - &fm * &szz * fm.transpose();
        out.noise.push(floor_eigenvalues(&noise, cfg.min_noise));
        out.fm.push(fm);
        out.fv.push(fv);
    }
    out
}

/// Mean and (biased) covariance of vectors.
pub(crate) fn mean_cov(v: &[DVector<f64>]) -> (DVector<f64>, DMatrix<f64>) {
    let d = v.first().map_or(0, |x| x.len());
    let n = v.len().max(1) as f64;
    let mut m = DVector::zeros(d);
    for x in v {
        m += x;
    }
    m /= n;
    let mut c = DMatrix::zeros(d, d);
    for x in v {
        let dx = x - &m;
        c += &dx * dx.transpose();
    }
    (m, c / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::PriorConfig;
    use closedloop_core::rng_from_seed;
    use closedloop_core::seed::standard_normal;

    /// Rollouts of x' = A x + B u + c with random actions.
    pub(crate) fn linear_samples(n: usize, t: usize, seed: u64) -> Samples {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, -0.05, 0.95]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 0.1]);
        let c = DVector::from_column_slice(&[0.01, 0.0]);
        let mut rng = rng_from_seed(seed);
        let mut s = Samples {
            x: vec![],
            u: vec![],
            noise: vec![],
            cost: vec![],
            success: vec![],
        };
        for _ in 0..n {
            // Random initial states: from a fixed x_0 the state directions the actions do
            // not excite would be unidentifiable in the first steps.
            let mut x = DVector::from_column_slice(&[
                1.0 + standard_normal(&mut rng),
                standard_normal(&mut rng),
            ]);
            let (mut xs, mut us) = (vec![x.clone()], vec![]);
            for _ in 0..t {
                let u = DVector::from_column_slice(&[standard_normal(&mut rng)]);
                x = &a * &x + &b * &u + &c;
                xs.push(x.clone());
                us.push(u);
            }
            s.noise.push(us.clone());
            s.cost.push(vec![0.0; t + 1]);
            s.x.push(xs);
            s.u.push(us);
        }
        s
    }

    #[test]
    fn recovers_linear_dynamics_exactly() {
        // N = 6 > dx + du + 1 rollouts pin the regression down without a prior.
        let s = linear_samples(6, 10, 3);
        let d = fit_dynamics(&s, None, &DynamicsConfig::default());
        for t in 0..10 {
            assert!((d.fm[t][(0, 0)] - 1.0).abs() < 1e-3, "{}", d.fm[t]);
            assert!((d.fm[t][(1, 2)] - 0.1).abs() < 1e-3);
            assert!((d.fv[t][0] - 0.01).abs() < 1e-3);
            assert!(d.noise[t].iter().all(|v| v.abs() < 1e-4));
        }
    }

    #[test]
    fn prior_makes_two_rollouts_enough() {
        let s = linear_samples(2, 20, 4);
        let many = linear_samples(30, 20, 5);
        let mut prior = DynamicsPrior::new(PriorConfig::default());
        prior.update(&[&many, &s], 9);
        let with = fit_dynamics(&s, Some(&prior), &DynamicsConfig::default());
        let x = DVector::from_column_slice(&[0.5, -0.2]);
        let u = DVector::from_column_slice(&[0.3]);
        let truth = DVector::from_column_slice(&[0.5 - 0.02 + 0.01, -0.025 - 0.19 + 0.03]);
        for t in 0..20 {
            let err = (with.predict(t, &x, &u) - &truth).norm();
            assert!(err < 0.02, "step {t}: {err}");
        }
    }
}
