//! Editing task instances after a reset: blending two episode-start states (positions and
//! mocap poses interpolated, rotations by normalised linear interpolation of their
//! quaternions — a curriculum moves gradually from demonstrated object poses to random ones,
//! thesis Sec. 2.5.3), and displacing one object (the thesis' adaptation experiments move
//! the door by 5 cm and the bottle by 5 cm and 30°, Sec. 2.5.2).

use crate::{MujocoEnv, SimError};
use closedloop_core::{Env, EnvState};
use mujoco_rs::mujoco_c::mjtJoint;

/// Normalised lerp of quaternion slices `a`, `b` into `out`, taking the shorter way round.
fn nlerp(a: &[f64], b: &[f64], alpha: f64, out: &mut [f64]) {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let sign = if dot < 0.0 { -1.0 } else { 1.0 };
    for i in 0..4 {
        out[i] = (1.0 - alpha) * a[i] + alpha * sign * b[i];
    }
    let n = out.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
    out.iter_mut().for_each(|v| *v /= n);
}

impl MujocoEnv {
    /// The state a fraction `alpha` ∈ [0, 1] of the way from `a` to `b` (both states of
    /// this env, e.g. two instances just after reset): joint positions, velocities and mocap
    /// poses blended, quaternions kept unit, kinematics recomputed.
    pub fn blend_states(
        &mut self,
        a: &EnvState,
        b: &EnvState,
        alpha: f64,
    ) -> Result<EnvState, SimError> {
        if !(0.0..=1.0).contains(&alpha) {
            return Err(SimError::InvalidValue {
                target: "blend fraction".into(),
                reason: format!("{alpha} is outside [0, 1]"),
            });
        }
        let read = |env: &mut MujocoEnv, s: &EnvState| -> Result<[Vec<f64>; 4], SimError> {
            env.set_state(s)?;
            let d = env.data();
            Ok([
                d.qpos().to_vec(),
                d.qvel().to_vec(),
                d.mocap_pos().iter().flatten().copied().collect(),
                d.mocap_quat().iter().flatten().copied().collect(),
            ])
        };
        let [qa, va, pa, ra] = read(self, a)?;
        let [qb, vb, pb, rb] = read(self, b)?;
        let lerp = |x: &[f64], y: &[f64]| -> Vec<f64> {
            x.iter().zip(y).map(|(p, q)| p + alpha * (q - p)).collect()
        };
        let mut q = lerp(&qa, &qb);
        let model = self.model();
        for j in 0..model.ffi().njnt as usize {
            let adr = model.jnt_qposadr()[j] as usize;
            let quat = match model.jnt_type()[j] {
                mjtJoint::mjJNT_FREE => Some(adr + 3),
                mjtJoint::mjJNT_BALL => Some(adr),
                _ => None,
            };
            if let Some(k) = quat {
                nlerp(&qa[k..k + 4], &qb[k..k + 4], alpha, &mut q[k..k + 4]);
            }
        }
        let v = lerp(&va, &vb);
        let p = lerp(&pa, &pb);
        let mut r = ra.clone();
        for (k, out) in r.chunks_mut(4).enumerate() {
            nlerp(&ra[4 * k..4 * k + 4], &rb[4 * k..4 * k + 4], alpha, out);
        }
        let d = self.data_mut();
        d.qpos_mut().copy_from_slice(&q);
        d.qvel_mut().copy_from_slice(&v);
        for (k, m) in d.mocap_pos_mut().iter_mut().enumerate() {
            m.copy_from_slice(&p[3 * k..3 * k + 3]);
        }
        for (k, m) in d.mocap_quat_mut().iter_mut().enumerate() {
            m.copy_from_slice(&r[4 * k..4 * k + 4]);
        }
        d.forward();
        Ok(self.get_state())
    }
}

/// Quaternion product a ⊗ b (w, x, y, z).
fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

impl MujocoEnv {
    /// Moves body `name` — a mocap body, or a body on a free joint — by `offset` (world
    /// frame, m) and turns it by `yaw_rad` about the world z axis through its origin; then
    /// recomputes the kinematics. For displacing an object of the current instance.
    pub fn displace_body(
        &mut self,
        name: &str,
        offset: [f64; 3],
        yaw_rad: f64,
    ) -> Result<(), SimError> {
        let id = crate::probe::lookup(self.model(), crate::probe::ObjKind::Body, name)?;
        let turn = [(0.5 * yaw_rad).cos(), 0.0, 0.0, (0.5 * yaw_rad).sin()];
        let mocap = self.model().body_mocapid()[id];
        let free = (0..self.model().ffi().njnt as usize).find(|&j| {
            self.model().jnt_bodyid()[j] as usize == id
                && self.model().jnt_type()[j] == mjtJoint::mjJNT_FREE
        });
        let adr = free.map(|j| self.model().jnt_qposadr()[j] as usize);
        let d = self.data_mut();
        if mocap >= 0 {
            let m = mocap as usize;
            for (p, o) in d.mocap_pos_mut()[m].iter_mut().zip(offset) {
                *p += o;
            }
            d.mocap_quat_mut()[m] = qmul(turn, d.mocap_quat_mut()[m]);
        } else if let Some(a) = adr {
            for (p, o) in d.qpos_mut()[a..a + 3].iter_mut().zip(offset) {
                *p += o;
            }
            let q = &mut d.qpos_mut()[a + 3..a + 7];
            let r = qmul(turn, [q[0], q[1], q[2], q[3]]);
            q.copy_from_slice(&r);
        } else {
            return Err(SimError::InvalidValue {
                target: format!("body {name}"),
                reason: "only mocap bodies and bodies on a free joint can be displaced".into(),
            });
        }
        d.forward();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::{MujocoEnv, Scene};
    use closedloop_core::Env;

    #[test]
    fn blending_moves_the_bottle_part_of_the_way_and_keeps_quaternions_unit() {
        let scene = Scene::load("arm7_pickplace_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        let names = env.spec().observation.names.clone();
        let mid = names
            .iter()
            .position(|n| n == "site:bottle_mid:x")
            .expect("mid");
        let xa = env.reset(1).expect("reset");
        let a = env.get_state();
        let xb = env.reset(2).expect("reset");
        let b = env.get_state();
        let s = env.blend_states(&a, &b, 0.25).expect("blend");
        env.set_state(&s).expect("set");
        let x = env.observe();
        for k in 0..2 {
            let want = xa[mid + k] + 0.25 * (xb[mid + k] - xa[mid + k]);
            assert!(
                (x[mid + k] - want).abs() < 0.01,
                "{k}: {} vs {want}",
                x[mid + k]
            );
        }
        let qn: f64 = env.data().qpos()[12..16].iter().map(|v| v * v).sum();
        assert!((qn - 1.0).abs() < 1e-9, "bottle quaternion norm² {qn}");
        assert_eq!(env.blend_states(&a, &b, 0.0).expect("blend"), {
            env.set_state(&a).expect("set");
            env.get_state()
        });
        assert!(env.blend_states(&a, &b, 1.5).is_err());
    }

    #[test]
    fn displacing_moves_mocap_and_free_bodies_and_refuses_others() {
        let scene = Scene::load("arm7_door_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        let names = env.spec().observation.names.clone();
        let h = names
            .iter()
            .position(|n| n == "site:handle:x")
            .expect("handle");
        let before = env.reset(3).expect("reset");
        env.displace_body("door_frame", [0.05, 0.0, 0.0], 0.0)
            .expect("move");
        let after = env.observe();
        assert!((after[h] - before[h] - 0.05).abs() < 1e-9);
        assert!(env.displace_body("link1", [0.0; 3], 0.0).is_err());
        let scene = Scene::load("arm7_pickplace_v1").expect("scene");
        let mut env = MujocoEnv::new(&scene, &[]).expect("env");
        env.reset(3).expect("reset");
        let q0 = env.data().qpos()[9..16].to_vec();
        env.displace_body("bottle", [0.0, 0.05, 0.0], std::f64::consts::FRAC_PI_6)
            .expect("move");
        let q = &env.data().qpos()[9..16];
        assert!((q[1] - q0[1] - 0.05).abs() < 1e-12);
        let yaw = |q: &[f64]| 2.0 * q[6].atan2(q[3]);
        assert!((yaw(q) - yaw(&q0) - std::f64::consts::FRAC_PI_6).abs() < 1e-9);
    }
}
