//! Quadratic cost approximation ĉ_t(z) = cc_t + cv_tᵀ z + ½ zᵀ Cm_t z over z = [x; u]
//! (thesis Sec. 3.3.1, 3.4.1), the average of per-sample second-order expansions so that a
//! non-quadratic cost is approximated where the rollouts actually went.
//!
//! [`StageCost`] is any per-step cost; its default expansion is by central finite
//! differences. [`ResolvedCost`] (the tasks' l(z) terms, Eq. A.1) expands analytically.
//! Stage layout follows [`crate::samples`]: step t < T costs the state x_t with the weights
//! of step t−1 (none at t = 0) plus the action u_t; step T is the terminal state cost.

use crate::Samples;
use closedloop_core::ResolvedCost;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// A per-step cost c_t(x_t, u_t); `u` is `None` at the terminal step T.
pub trait StageCost: Sync {
    /// The cost.
    fn value(&self, t: usize, x: &[f64], u: Option<&[f64]>) -> f64;

    /// Value, gradient (dx+du, zeros for u at T) and Hessian at (x, u). Default: central
    /// finite differences with step 1e-4·(1+|z_i|).
    fn expand(
        &self,
        t: usize,
        x: &[f64],
        u: Option<&[f64]>,
        du: usize,
    ) -> (f64, DVector<f64>, DMatrix<f64>) {
        let dx = x.len();
        let mut z: Vec<f64> = x.to_vec();
        z.extend(u.map_or(vec![0.0; du], <[f64]>::to_vec));
        let n = if u.is_some() { dx + du } else { dx };
        let eval = |z: &[f64]| self.value(t, &z[..dx], u.map(|_| &z[dx..]));
        let f0 = eval(&z);
        let mut g = DVector::zeros(dx + du);
        let mut h = DMatrix::zeros(dx + du, dx + du);
        let step: Vec<f64> = z.iter().map(|v| 1e-4 * (1.0 + v.abs())).collect();
        for i in 0..n {
            let mut zp = z.clone();
            zp[i] += step[i];
            let mut zm = z.clone();
            zm[i] -= step[i];
            let (fp, fm) = (eval(&zp), eval(&zm));
            g[i] = (fp - fm) / (2.0 * step[i]);
            h[(i, i)] = (fp - 2.0 * f0 + fm) / (step[i] * step[i]);
            for j in 0..i {
                let mut zz = [zp.clone(), zp.clone(), zm.clone(), zm.clone()];
                zz[0][j] += step[j];
                zz[1][j] -= step[j];
                zz[2][j] += step[j];
                zz[3][j] -= step[j];
                let v = (eval(&zz[0]) - eval(&zz[1]) - eval(&zz[2]) + eval(&zz[3]))
                    / (4.0 * step[i] * step[j]);
                h[(i, j)] = v;
                h[(j, i)] = v;
            }
        }
        (f0, g, h)
    }
}

impl StageCost for ResolvedCost {
    fn value(&self, t: usize, x: &[f64], u: Option<&[f64]>) -> f64 {
        let state = if t == 0 {
            0.0
        } else {
            self.state_value(x, t - 1)
        };
        let action = u.map_or(0.0, |u| {
            let d = self.action_diag(t, u.len());
            u.iter().zip(&d).map(|(a, w)| w * a * a).sum::<f64>()
        });
        state + action
    }

    fn expand(
        &self,
        t: usize,
        x: &[f64],
        u: Option<&[f64]>,
        du: usize,
    ) -> (f64, DVector<f64>, DMatrix<f64>) {
        let dx = x.len();
        let mut g = DVector::zeros(dx + du);
        let mut h = DMatrix::zeros(dx + du, dx + du);
        let mut v = 0.0;
        if t > 0 {
            let e = self.state_expansion(x, t - 1);
            v += e.value;
            g.rows_mut(0, dx).copy_from_slice(&e.grad);
            h.view_mut((0, 0), (dx, dx))
                .copy_from(&DMatrix::from_row_slice(dx, dx, &e.hess));
        }
        if let Some(u) = u {
            let d = self.action_diag(t, du);
            for (i, (a, w)) in u.iter().zip(&d).enumerate() {
                v += w * a * a;
                g[dx + i] = 2.0 * w * a;
                h[(dx + i, dx + i)] = 2.0 * w;
            }
        }
        (v, g, h)
    }
}

/// The quadratic approximation over T+1 stages (the last with zero action part).
#[derive(Debug, Clone, PartialEq)]
pub struct QuadraticCost {
    /// Cm_t, (dx+du)².
    pub cm: Vec<DMatrix<f64>>,
    /// cv_t, dx+du.
    pub cv: Vec<DVector<f64>>,
    /// cc_t.
    pub cc: Vec<f64>,
}

impl QuadraticCost {
    /// ĉ_t(z).
    pub fn eval(&self, t: usize, z: &DVector<f64>) -> f64 {
        self.cc[t] + self.cv[t].dot(z) + 0.5 * (z.transpose() * &self.cm[t] * z)[(0, 0)]
    }

    /// Averages the expansions of `cost` at every sample's (x_t, u_t), written in absolute
    /// form so that ĉ_t is exact for quadratic costs.
    pub fn from_samples(cost: &dyn StageCost, s: &Samples) -> Self {
        let (n, t_max, dx, du) = (s.len(), s.horizon(), s.dx(), s.du());
        let dz = dx + du;
        let per_step: Vec<(DMatrix<f64>, DVector<f64>, f64)> = (0..=t_max)
            .into_par_iter()
            .map(|t| {
                let mut cm = DMatrix::zeros(dz, dz);
                let mut cv = DVector::zeros(dz);
                let mut cc = 0.0;
                for i in 0..n {
                    let u = (t < t_max).then(|| s.u[i][t].as_slice());
                    let (v, g, h) = cost.expand(t, s.x[i][t].as_slice(), u, du);
                    let mut z = DVector::zeros(dz);
                    z.rows_mut(0, dx).copy_from(&s.x[i][t]);
                    if t < t_max {
                        z.rows_mut(dx, du).copy_from(&s.u[i][t]);
                    }
                    let hz = &h * &z;
                    cc += v - g.dot(&z) + 0.5 * z.dot(&hz);
                    cv += &g - &hz;
                    cm += &h;
                }
                let nf = n.max(1) as f64;
                (crate::spd::symmetrize(&(cm / nf)), cv / nf, cc / nf)
            })
            .collect();
        let mut out = Self {
            cm: vec![],
            cv: vec![],
            cc: vec![],
        };
        for (cm, cv, cc) in per_step {
            out.cm.push(cm);
            out.cv.push(cv);
            out.cc.push(cc);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Quartic;
    impl StageCost for Quartic {
        fn value(&self, _t: usize, x: &[f64], u: Option<&[f64]>) -> f64 {
            x[0].powi(4) + x[0] * x[1] + u.map_or(0.0, |u| 3.0 * u[0] * u[0] * x[1])
        }
    }

    #[test]
    fn finite_differences_match_analytic_derivatives() {
        let (v, g, h) = Quartic.expand(1, &[0.5, -1.0], Some(&[2.0]), 1);
        assert!((v - (0.0625 - 0.5 - 12.0)).abs() < 1e-12);
        let g_true = [4.0 * 0.125 - 1.0, 0.5 + 12.0, -12.0];
        for i in 0..3 {
            assert!((g[i] - g_true[i]).abs() < 1e-5, "{g}");
        }
        assert!((h[(0, 0)] - 12.0 * 0.25).abs() < 1e-3);
        assert!((h[(1, 2)] - 12.0).abs() < 1e-3 && (h[(2, 1)] - 12.0).abs() < 1e-3);
        assert!((h[(2, 2)] + 6.0).abs() < 1e-3);
    }
}
