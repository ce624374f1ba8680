//! Initial TVLG controllers (thesis Sec. 3.6.1: "initialized ... to hold the initial
//! position"): the reference implementation's `init_lqr` — the LQR solution of a guessed
//! double-integrator model under a stiffness cost around the initial state. It does not
//! use the task's cost or its real dynamics.
//!
//! Model (per actuated joint i, control period dt, gain g_i): q_i' = q_i + dt q̇_i + dt² g_i u_i,
//! q̇_i' = q̇_i + dt g_i u_i, every other state dimension predicted as 0 (as the reference
//! does). Cost per step: ½ [(x − x₀)ᵀ L (x − x₀) + uᵀu] / σ², L = diag(s on positions,
//! s·s_v on velocities, 0 elsewhere), σ² = `variance`, the last step weighted `final_weight`.
//! Because the whole cost is divided by σ², the gains do not depend on it, and the
//! controller's covariance Q_uu⁻¹ scales with it: σ² sets the exploration.
//!
//! Unlike the reference (which assumes the first dU state dimensions are the joint
//! positions and the next dU their velocities), positions and velocities are named by
//! index, so a state whose layout is [6 positions, 6 velocities, …] with 4 actuated joints
//! (the gripper pusher) gets the PD the reference intended.

use crate::TrajError;
use crate::Tvlg;
use crate::spd::cholesky;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// `init_lqr`'s settings (the reference's defaults: variance 1, stiffness 1, velocity
/// stiffness 0.5, final weight 1, unit gains).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InitLqr {
    /// σ²: the scale of the controller's covariance (reference `init_var`).
    pub variance: f64,
    /// Stiffness s on the joint positions.
    pub stiffness: f64,
    /// Velocity stiffness multiplier s_v.
    pub stiffness_vel: f64,
    /// Weight of the last step's cost.
    pub final_weight: f64,
    /// Per-action gain g_i of the guessed model (reference `init_gains`; empty = 1).
    pub gains: Vec<f64>,
    /// Control period dt (s).
    pub dt: f64,
    /// State index of each action's joint position.
    pub positions: Vec<usize>,
    /// State index of each action's joint velocity.
    pub velocities: Vec<usize>,
}

/// How the local controllers start.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitController {
    /// K = 0, k = the given action, C = the configured initial covariance.
    #[default]
    Zero,
    /// The reference's `init_lqr` around each condition's initial state.
    Lqr(InitLqr),
}

impl InitLqr {
    /// The reference's defaults (`INIT_LG_LQR`: σ² 1, stiffness 1, velocity stiffness 0.5,
    /// final weight 1, unit gains) for a control period `dt` and the actuated joints'
    /// position and velocity indices.
    pub fn new(dt: f64, positions: Vec<usize>, velocities: Vec<usize>) -> Self {
        Self {
            variance: 1.0,
            stiffness: 1.0,
            stiffness_vel: 0.5,
            final_weight: 1.0,
            gains: Vec::new(),
            dt,
            positions,
            velocities,
        }
    }

    /// The controller over `horizon` steps that holds `x0` (dx values).
    pub fn controller(
        &self,
        x0: &[f64],
        horizon: usize,
        min_variance: f64,
    ) -> Result<Tvlg, TrajError> {
        let (dx, du) = (x0.len(), self.positions.len());
        let bad = |m: String| Err(TrajError::Config(format!("init_lqr: {m}")));
        if du == 0 || self.velocities.len() != du {
            return bad(format!(
                "{} position and {} velocity indices (one of each per action, at least one)",
                du,
                self.velocities.len()
            ));
        }
        if let Some(i) = self
            .positions
            .iter()
            .chain(&self.velocities)
            .find(|i| **i >= dx)
        {
            return bad(format!(
                "state index {i} is outside the {dx}-dimensional state"
            ));
        }
        if !self.gains.is_empty() && self.gains.len() != du {
            return bad(format!("{} gains for {du} actions", self.gains.len()));
        }
        let positive = |v: f64| v > 0.0;
        if !positive(self.variance) || !positive(self.dt) || !positive(self.final_weight) {
            return bad("variance, dt and final_weight must be positive".into());
        }
        let n = dx + du;
        let gain = |i: usize| self.gains.get(i).copied().unwrap_or(1.0);
        let mut fd = DMatrix::zeros(dx, n);
        for i in 0..du {
            let (p, v) = (self.positions[i], self.velocities[i]);
            fd[(p, p)] = 1.0;
            fd[(p, v)] = self.dt;
            fd[(p, dx + i)] = self.dt * self.dt * gain(i);
            fd[(v, v)] = 1.0;
            fd[(v, dx + i)] = self.dt * gain(i);
        }
        let mut ltt = DMatrix::zeros(n, n);
        for i in 0..du {
            ltt[(self.positions[i], self.positions[i])] = self.stiffness;
            ltt[(self.velocities[i], self.velocities[i])] = self.stiffness * self.stiffness_vel;
            ltt[(dx + i, dx + i)] = 1.0;
        }
        ltt /= self.variance;
        let mut z0 = DVector::zeros(n);
        z0.rows_mut(0, dx).copy_from_slice(x0);
        let lt = -(&ltt * z0);
        let mut vxx = DMatrix::zeros(dx, dx);
        let mut vx = DVector::zeros(dx);
        let mut gains = vec![DMatrix::zeros(du, dx); horizon];
        let mut offsets = vec![DVector::zeros(du); horizon];
        let mut covs = vec![DMatrix::zeros(du, du); horizon];
        let fdt = fd.transpose();
        for t in (0..horizon).rev() {
            let w = if t + 1 == horizon {
                self.final_weight
            } else {
                1.0
            };
            let qtt = &ltt * w + &fdt * &vxx * &fd;
            let qt = &lt * w + &fdt * &vx;
            let quu = qtt.view((dx, dx), (du, du)).into_owned();
            let Some(chol) = cholesky(&quu) else {
                return bad(format!("Q_uu is not positive definite at step {t}"));
            };
            let qux = qtt.view((dx, 0), (du, dx)).into_owned();
            let k = -chol.solve(&qt.rows(dx, du).into_owned());
            let kk = -chol.solve(&qux);
            let qxu = qux.transpose();
            vxx = qtt.view((0, 0), (dx, dx)) + &qxu * &kk;
            vxx = 0.5 * (&vxx + vxx.transpose());
            vx = qt.rows(0, dx) + &qxu * &k;
            covs[t] = chol.inverse();
            gains[t] = kk;
            offsets[t] = k;
        }
        Ok(Tvlg::new(gains, offsets, covs, min_variance))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg(variance: f64) -> InitLqr {
        InitLqr {
            variance,
            ..InitLqr::new(0.05, vec![0], vec![2])
        }
    }

    #[test]
    fn holds_the_initial_state_with_pd_gains_and_covariance_scaling_with_variance() {
        let x0 = [0.3, 7.0, 0.0];
        let a = cfg(1.0).controller(&x0, 50, 1e-12).expect("controller");
        let b = cfg(10.0).controller(&x0, 50, 1e-12).expect("controller");
        for t in 0..50 {
            // At x0 the mean action is zero; off it, the action pushes back (P and D < 0)
            // — except at the last step, whose action nothing after it feels (K = 0 there).
            assert!(a.mean_action(t, &x0)[0].abs() < 1e-9);
            if t < 49 {
                assert!(
                    a.gains[t][(0, 0)] < 0.0 && a.gains[t][(0, 2)] < 0.0,
                    "step {t}"
                );
            } else {
                assert!(a.gains[t].iter().all(|g| *g == 0.0));
            }
            // The unmodelled dimension gets no feedback.
            assert_eq!(a.gains[t][(0, 1)], 0.0);
            // Gains do not depend on σ², the covariance is proportional to it.
            assert!((a.gains[t][(0, 0)] - b.gains[t][(0, 0)]).abs() < 1e-9);
            assert!((b.cov(t)[(0, 0)] / a.cov(t)[(0, 0)] - 10.0).abs() < 1e-6);
        }
        // The last step's covariance is the plain σ² / (1 + …) bound: at most σ².
        assert!(b.cov(49)[(0, 0)] <= 10.0 + 1e-9);
    }

    #[test]
    fn bad_indices_are_errors() {
        let mut c = cfg(1.0);
        c.velocities = vec![5];
        assert!(c.controller(&[0.0; 3], 10, 1e-9).is_err());
        c.velocities = vec![];
        assert!(c.controller(&[0.0; 3], 10, 1e-9).is_err());
    }
}
