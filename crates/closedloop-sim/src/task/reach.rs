//! Jacobian-transpose reaching: the scripted controller behind the demonstrations of the
//! reaching and pushing tasks. τ = Jᵀ(Kp (x* − x) − Kd ẋ) − Kq q̇ on a subset of dofs,
//! divided by the actuators' gears to give controls.

use super::Data;

/// Gains and the actuated dofs of a Jacobian-transpose controller.
#[derive(Debug, Clone)]
pub(crate) struct JtReach {
    /// Site whose position is driven.
    pub site: usize,
    /// (dof index, actuator gear) for each actuated dof, in control order.
    pub dofs: Vec<(usize, f64)>,
    /// Task-space stiffness (N/m).
    pub kp: f64,
    /// Task-space damping (N·s/m).
    pub kd: f64,
    /// Joint-space damping (N·m·s/rad).
    pub kq: f64,
    /// Which world axes are controlled (e.g. x, y only for planar pushing).
    pub axes: [bool; 3],
}

impl JtReach {
    /// Controls (one per entry of `dofs`, clipped to [-1, 1]) that pull the site to `target`.
    pub fn controls(&self, data: &Data, target: &[f64; 3]) -> Vec<f64> {
        let nv = data.model().ffi().nv as usize;
        let (jacp, _) = data.jac_site(true, false, self.site);
        let x = data.site_xpos()[self.site];
        let mut xdot = [0.0; 3];
        for (k, xd) in xdot.iter_mut().enumerate() {
            *xd = (0..nv).map(|j| jacp[k * nv + j] * data.qvel()[j]).sum();
        }
        let force: Vec<f64> = (0..3)
            .map(|k| {
                if self.axes[k] {
                    self.kp * (target[k] - x[k]) - self.kd * xdot[k]
                } else {
                    0.0
                }
            })
            .collect();
        self.dofs
            .iter()
            .map(|&(dof, gear)| {
                let tau: f64 = (0..3).map(|k| jacp[k * nv + dof] * force[k]).sum::<f64>()
                    - self.kq * data.qvel()[dof];
                (tau / gear).clamp(-1.0, 1.0)
            })
            .collect()
    }
}
