//! A bare simulator for re-simulating recorded data (the gap diagnosis' multiple shooting):
//! set the observed part of the state from an observation, keep the unobserved part,
//! step single simulator steps with given controls, read named probes. Unlike
//! [`crate::MujocoEnv`] it has no task, reward, frame skip or action clipping beyond the
//! actuators' own `ctrlrange` — the caller owns timing and command processing.

use crate::env::{bad_acceleration_warnings, diverged};
use crate::overrides::Override;
use crate::probe::Probe;
use crate::task::Data;
use crate::{Scene, SimError};
use mujoco_rs::prelude::MjData;

/// A scene (with overrides) and probes over it.
pub struct Shooter {
    data: Data,
    probes: Vec<Probe>,
}

impl Shooter {
    /// The scene with `overrides` applied, reading `names`.
    pub fn new(scene: &Scene, overrides: &[Override], names: &[String]) -> Result<Self, SimError> {
        let model = scene.model_with(overrides)?;
        let probes = Probe::parse_all(&model, names)?;
        let data = MjData::try_new(model)
            .map_err(|e| SimError::Render(format!("MjData allocation: {e}")))?;
        Ok(Self { data, probes })
    }

    /// Simulator timestep (s).
    pub fn timestep(&self) -> f64 {
        self.data.model().opt().timestep
    }

    /// Number of actuators.
    pub fn nu(&self) -> usize {
        self.data.model().ffi().nu as usize
    }

    /// Starts from `qpos`/`qvel` if given (full vectors), else from the model's qpos0 at
    /// rest; then overwrites the observed joint coordinates with `observed` (values in
    /// probe order) and recomputes the derived quantities.
    pub fn start(
        &mut self,
        qpos: Option<&[f64]>,
        qvel: Option<&[f64]>,
        observed: &[f64],
    ) -> Result<(), SimError> {
        self.data.reset();
        if let Some(q) = qpos {
            copy_checked(self.data.qpos_mut(), q, "initial qpos")?;
        }
        if let Some(v) = qvel {
            copy_checked(self.data.qvel_mut(), v, "initial qvel")?;
        }
        if qpos.is_none() {
            self.anchor(observed, false);
        }
        self.data.forward();
        Ok(())
    }

    /// Overwrites the observed joint positions (and velocities, when `with_velocities`)
    /// with `observed` (probe order), keeping every unobserved coordinate, then runs
    /// `mj_forward`.
    pub fn anchor(&mut self, observed: &[f64], with_velocities: bool) {
        for (p, v) in self.probes.iter().zip(observed) {
            if let Some(a) = p.qpos_address() {
                self.data.qpos_mut()[a] = *v;
            } else if let (true, Some(a)) = (with_velocities, p.qvel_address()) {
                self.data.qvel_mut()[a] = *v;
            }
        }
        self.data.forward();
    }

    /// Per probe: the dof of a `qpos:` probe on a hinge or slide joint (whose velocity a
    /// caller may estimate from positions when no `qvel:` probe reads it).
    pub fn position_dofs(&self) -> Vec<Option<usize>> {
        let m = self.data.model();
        let (types, qadr, dadr) = (m.jnt_type(), m.jnt_qposadr(), m.jnt_dofadr());
        self.probes
            .iter()
            .map(|p| {
                let a = p.qpos_address()?;
                (0..types.len())
                    .find(|&j| {
                        qadr[j] as usize == a
                            && matches!(
                                types[j],
                                mujoco_rs::mujoco_c::mjtJoint::mjJNT_HINGE
                                    | mujoco_rs::mujoco_c::mjtJoint::mjJNT_SLIDE
                            )
                    })
                    .map(|j| dadr[j] as usize)
            })
            .collect()
    }

    /// Sets the given `(dof, velocity)` pairs and runs `mj_forward`.
    pub fn set_velocities(&mut self, pairs: &[(usize, f64)]) {
        if pairs.is_empty() {
            return;
        }
        for &(d, v) in pairs {
            self.data.qvel_mut()[d] = v;
        }
        self.data.forward();
    }

    /// Number of degrees of freedom (velocity coordinates).
    pub fn nv(&self) -> usize {
        self.data.model().ffi().nv as usize
    }

    /// Sets the applied generalised force (`qfrc_applied`, nv values) that acts from the
    /// next step on, until set again — e.g. a disturbance drawn per frame.
    pub fn set_applied(&mut self, qfrc: &[f64]) {
        self.data.qfrc_applied_mut().copy_from_slice(qfrc);
    }

    /// One simulator step with `ctrl` (actuator order); a non-finite or exploding state is
    /// [`SimError::Diverged`].
    pub fn step(&mut self, ctrl: &[f64]) -> Result<(), SimError> {
        self.data.ctrl_mut().copy_from_slice(ctrl);
        let before = bad_acceleration_warnings(&self.data);
        self.data.step();
        if diverged(&self.data, before) {
            return Err(SimError::Diverged {
                time_s: self.data.time(),
            });
        }
        Ok(())
    }

    /// The probes' current values.
    pub fn read(&self) -> Vec<f64> {
        self.probes.iter().map(|p| p.read(&self.data)).collect()
    }

    /// The joint-space inertia matrix M(q) at the current state, row-major nv × nv.
    pub fn mass_matrix(&self) -> Vec<f64> {
        let nv = self.data.model().ffi().nv as usize;
        let mut m = vec![0.0; nv * nv];
        // full_m only fails on a wrongly sized buffer, which this one is not.
        let _ = self.data.full_m(&mut m);
        m
    }

    /// Per probe: the dof address of a `qvel:` probe.
    pub fn velocity_dofs(&self) -> Vec<Option<usize>> {
        self.probes.iter().map(Probe::qvel_address).collect()
    }

    /// Number of active contacts after the last step or anchor.
    pub fn contacts(&self) -> usize {
        self.data.ffi().ncon.max(0) as usize
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.data.time()
    }
}

fn copy_checked(dst: &mut [f64], src: &[f64], what: &str) -> Result<(), SimError> {
    if dst.len() != src.len() {
        return Err(SimError::InvalidValue {
            target: what.into(),
            reason: format!("{} values, the model has {}", src.len(), dst.len()),
        });
    }
    dst.copy_from_slice(src);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stepping from an anchored state reproduces the same steps from the same state, and
    /// the anchor keeps what is not observed.
    #[test]
    fn anchors_keep_the_unobserved_state_and_steps_are_deterministic() {
        let scene = Scene::load("gap_arm_v1").expect("scene");
        let names: Vec<String> = ["qpos:elbow", "qvel:elbow"].map(String::from).to_vec();
        let mut s = Shooter::new(&scene, &[], &names).expect("shooter");
        s.start(None, None, &[0.3, 0.0]).expect("start");
        assert_eq!(s.read(), vec![0.3, 0.0]);
        let ctrl = vec![1.0, -2.0, 0.5];
        for _ in 0..50 {
            s.step(&ctrl).expect("step");
        }
        let a = s.read();
        assert!(a[1].abs() > 1e-3, "the elbow moves: {a:?}");
        s.start(None, None, &[0.3, 0.0]).expect("start");
        for _ in 0..50 {
            s.step(&ctrl).expect("step");
        }
        assert_eq!(s.read(), a);
        s.anchor(&[-0.2, 0.7], true);
        assert_eq!(s.read(), vec![-0.2, 0.7]);
        let err = s
            .start(Some(&[0.0; 2]), None, &[])
            .expect_err("wrong length");
        assert!(err.to_string().contains("initial qpos"), "{err}");
        s.anchor(&[-0.2, 0.7], true);
        let m = s.mass_matrix();
        assert!(
            m[0] > 0.0 && m[4] > 0.0 && m[8] > 0.0 && (m[5] - m[7]).abs() < 1e-12,
            "{m:?}"
        );
        assert_eq!(s.velocity_dofs(), vec![None, Some(2)]);
    }
}
