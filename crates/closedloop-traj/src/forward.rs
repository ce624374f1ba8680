//! The forward pass of a TVLG controller through TVLG dynamics: Gaussian state–action
//! marginals p(x_t, u_t), the expected quadratic cost under them, and the per-step KL
//! divergence between two controllers under a state distribution,
//! E_{x∼p(x_t)} KL(p(u|x) ‖ q(u|x)) (thesis Eq. 3.1, A.1.1).

use crate::Tvlg;
use crate::cost::QuadraticCost;
use crate::dynamics::LinearDynamics;
use crate::spd::symmetrize;
use nalgebra::{DMatrix, DVector};

/// State marginals x_0..x_T and joint marginals (x_t, u_t), t < T.
#[derive(Debug, Clone)]
pub struct Marginals {
    /// E[x_t], T+1.
    pub x_mean: Vec<DVector<f64>>,
    /// Cov[x_t], T+1.
    pub x_cov: Vec<DMatrix<f64>>,
    /// E[(x_t, u_t)], T.
    pub z_mean: Vec<DVector<f64>>,
    /// Cov[(x_t, u_t)], T.
    pub z_cov: Vec<DMatrix<f64>>,
}

/// Propagates `c` through `d` from d's initial-state Gaussian.
pub fn forward(c: &Tvlg, d: &LinearDynamics) -> Marginals {
    let (t_max, dx, du) = (c.horizon(), c.dx(), c.du());
    let mut m = Marginals {
        x_mean: Vec::with_capacity(t_max + 1),
        x_cov: Vec::with_capacity(t_max + 1),
        z_mean: Vec::with_capacity(t_max),
        z_cov: Vec::with_capacity(t_max),
    };
    let (mut mx, mut sx) = (d.x0_mean.clone(), d.x0_cov.clone());
    for t in 0..t_max {
        let k = &c.gains[t];
        let mu = k * &mx + &c.offsets[t];
        let sxk = &sx * k.transpose();
        let mut mz = DVector::zeros(dx + du);
        mz.rows_mut(0, dx).copy_from(&mx);
        mz.rows_mut(dx, du).copy_from(&mu);
        let mut sz = DMatrix::zeros(dx + du, dx + du);
        sz.view_mut((0, 0), (dx, dx)).copy_from(&sx);
        sz.view_mut((0, dx), (dx, du)).copy_from(&sxk);
        sz.view_mut((dx, 0), (du, dx)).copy_from(&sxk.transpose());
        sz.view_mut((dx, dx), (du, du))
            .copy_from(&(k * &sxk + c.cov(t)));
        m.x_mean.push(mx);
        m.x_cov.push(sx);
        mx = &d.fm[t] * &mz + &d.fv[t];
        sx = symmetrize(&(&d.fm[t] * &sz * d.fm[t].transpose() + &d.noise[t]));
        m.z_mean.push(mz);
        m.z_cov.push(sz);
    }
    m.x_mean.push(mx);
    m.x_cov.push(sx);
    m
}

/// Expected cost per stage (T+1) of the quadratic approximation under `m`.
pub fn expected_cost(m: &Marginals, q: &QuadraticCost) -> Vec<f64> {
    let t_max = m.z_mean.len();
    let quad = |t: usize, mu: &DVector<f64>, sigma: &DMatrix<f64>, n: usize| {
        let cm = q.cm[t].view((0, 0), (n, n));
        let cv = q.cv[t].rows(0, n);
        q.cc[t]
            + 0.5 * (cm.component_mul(sigma)).sum()
            + 0.5 * (mu.transpose() * cm * mu)[(0, 0)]
            + cv.dot(mu)
    };
    let mut out: Vec<f64> = (0..t_max)
        .map(|t| quad(t, &m.z_mean[t], &m.z_cov[t], m.z_mean[t].len()))
        .collect();
    let dx = m.x_mean[t_max].len();
    out.push(quad(t_max, &m.x_mean[t_max], &m.x_cov[t_max], dx));
    out
}

/// E_{x∼N(μ_t, Σ_t)} KL(p(u|x) ‖ q(u|x)) for every step t < T.
pub fn kl_per_step(
    p: &Tvlg,
    q: &Tvlg,
    x_mean: &[DVector<f64>],
    x_cov: &[DMatrix<f64>],
) -> Vec<f64> {
    (0..p.horizon())
        .map(|t| {
            let du = p.du() as f64;
            let qi = q.inv_cov(t);
            let dk = &p.gains[t] - &q.gains[t];
            let dm = &dk * &x_mean[t] + &p.offsets[t] - &q.offsets[t];
            let tr = (qi * p.cov(t)).trace();
            let mahal = (dm.transpose() * qi * &dm)[(0, 0)];
            let spread = (dk.transpose() * qi * &dk).component_mul(&x_cov[t]).sum();
            let kl = 0.5 * (tr - du + q.log_det_cov(t) - p.log_det_cov(t) + mahal + spread);
            // Unmeasurable (a non-finite state distribution downstream of an unusable
            // model) reads as unbounded, never as zero: `f64::max` would turn NaN into 0.
            if kl.is_nan() {
                f64::INFINITY
            } else {
                kl.max(0.0)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dynamics(t: usize) -> LinearDynamics {
        LinearDynamics {
            fm: vec![DMatrix::from_row_slice(1, 2, &[1.0, 1.0]); t],
            fv: vec![DVector::zeros(1); t],
            noise: vec![DMatrix::identity(1, 1) * 0.01; t],
            x0_mean: DVector::from_column_slice(&[1.0]),
            x0_cov: DMatrix::identity(1, 1) * 0.1,
        }
    }

    #[test]
    fn marginals_follow_the_linear_recursion() {
        let c = Tvlg::constant(3, 1, &[0.5], 0.2);
        let m = forward(&c, &dynamics(3));
        assert!((m.x_mean[3][0] - 2.5).abs() < 1e-12);
        // Var x_{t+1} = Var x_t + Var u_t + 0.01.
        assert!((m.x_cov[1][(0, 0)] - (0.1 + 0.2 + 0.01)).abs() < 1e-12);
    }

    #[test]
    fn kl_of_a_controller_with_itself_is_zero_and_positive_otherwise() {
        let c = Tvlg::constant(2, 1, &[0.5], 0.2);
        let m = forward(&c, &dynamics(2));
        assert!(
            kl_per_step(&c, &c, &m.x_mean, &m.x_cov)
                .iter()
                .all(|k| k.abs() < 1e-12)
        );
        let mut d = c.clone();
        d.offsets[0][0] = 1.5;
        // Mean shift of 1 under variance 0.2: KL = ½·1/0.2.
        let kl = kl_per_step(&d, &c, &m.x_mean, &m.x_cov);
        assert!((kl[0] - 2.5).abs() < 1e-9 && kl[1].abs() < 1e-12);
    }
}
