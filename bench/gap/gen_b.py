#!/usr/bin/env python3
"""Generator B of the sim-to-real gap benchmark, written apart from make_dataset.py and
sharing none of its code: other controllers, noise, timing and effects.

- Controllers: `pd` — a PD on a reference trajectory (smooth random waypoints, cubic
  interpolation) plus gravity compensation computed with the nominal model at the *true*
  state; `learned` — a closed-loop policy fitted by ridge regression (behaviour cloning)
  to that PD expert on 40 expert rollouts, run on the *noisy* readings (features: position
  error, velocity, sin/cos of the positions, the reference's velocity, a bias).
- Noise: per-dimension measurement levels drawn per dataset (positions 5e-5..8e-4,
  velocities 2e-3..3e-2), optional encoder quantisation of positions, and process noise:
  a white generalised force per dof held for one frame (noise that enters the loop).
- `--positions-only`: no qvel columns (real encoders).
- Delays use zero-filled buffers: before the recording nothing was commanded, and a
  delayed sensor reads 0 until its first value arrives.
- Effects (values as closedloop's library defines them): actuator_delay, actuator_gain,
  joint_friction, joint_damping, joint_armature, body_mass, contact_friction,
  sensor_bias, sensor_delay; out of the library: `cogging` (τ = −A sin(6 q) on a joint)
  and `drag` (τ = −c q̇|q̇| on a joint).

Usage: python gen_b.py --scene scenes/x.xml --out DIR [--effect name:target=value ...]
    [--controller pd|learned] [--episodes 24] [--frames 150] [--fps 50] [--seed 0]
    [--positions-only] [--quantize RAD] [--process-noise SCALE]
"""

import argparse
import json
import os
import sys

import mujoco
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lerobot  # noqa: E402  (the LeRobot v3.0 writer; format only)

OBJ = mujoco.mjtObj


def hinge_slide(m):
    kinds = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    return [j for j in range(m.njnt) if int(m.jnt_type[j]) in kinds]


class Plant:
    """The "real" system: a model with the hidden effects applied."""

    def __init__(self, path, effects):
        self.m = mujoco.MjModel.from_xml_path(path)
        self.d = mujoco.MjData(self.m)
        self.extra = []  # (kind, dof, value) torques outside the library
        self.cmd_delay = np.zeros(self.m.nu)
        self.sensor = []  # (kind, column name, value)
        for name, target, value in effects:
            self.apply(name, target, value)
        # Masses, inertias and armatures feed MuJoCo's derived constants (the invweights that
        # scale every constraint's softness); left stale, a heavier puck slides with about a
        # quarter of its friction, which no real heavier puck does. Recompute them.
        mujoco.mj_setConst(self.m, self.d)

    def _ids(self, obj, target, count):
        if target == "all":
            return range(count)
        i = mujoco.mj_name2id(self.m, obj, target)
        assert i >= 0, f"{target} not found"
        return [i]

    def apply(self, name, target, value):
        m = self.m
        if name == "actuator_gain":
            for a in self._ids(OBJ.mjOBJ_ACTUATOR, target, m.nu):
                m.actuator_gear[a, 0] *= value  # motors: the gear scales the torque
        elif name == "actuator_delay":
            for a in self._ids(OBJ.mjOBJ_ACTUATOR, target, m.nu):
                self.cmd_delay[a] = value
        elif name in ("joint_friction", "joint_damping", "joint_armature"):
            arr = {"joint_friction": m.dof_frictionloss, "joint_damping": m.dof_damping,
                   "joint_armature": m.dof_armature}[name]
            for j in self._ids(OBJ.mjOBJ_JOINT, target, m.njnt):
                arr[m.jnt_dofadr[j]] = value
        elif name == "body_mass":
            for b in self._ids(OBJ.mjOBJ_BODY, target, m.nbody):
                m.body_mass[b] *= value
                m.body_inertia[b] *= value
        elif name == "contact_friction":
            for g in self._ids(OBJ.mjOBJ_GEOM, target, m.ngeom):
                m.geom_friction[g, 0] = value
        elif name in ("cogging", "drag"):
            j = mujoco.mj_name2id(m, OBJ.mjOBJ_JOINT, target)
            self.extra.append((name, int(m.jnt_dofadr[j]), int(m.jnt_qposadr[j]), value))
        elif name in ("sensor_bias", "sensor_delay"):
            self.sensor.append((name, target, value))
        else:
            raise SystemExit(f"generator B has no effect {name!r}")

    def extra_torque(self):
        tau = np.zeros(self.m.nv)
        for kind, dof, qadr, value in self.extra:
            if kind == "cogging":
                tau[dof] -= value * np.sin(6.0 * self.d.qpos[qadr])
            else:
                v = self.d.qvel[dof]
                tau[dof] -= value * v * abs(v)
        return tau


class Reference:
    """Smooth random joint references: waypoints every 0.6-1.2 s, cubic (Catmull-Rom)."""

    def __init__(self, lo, hi, duration, rng):
        self.knots_t, self.knots_q = [], []
        t = -1.0
        while t < duration + 2.0:
            self.knots_t.append(t)
            self.knots_q.append(rng.uniform(lo, hi))
            t += rng.uniform(0.6, 1.2)
        self.knots_t, self.knots_q = np.array(self.knots_t), np.array(self.knots_q)

    def __call__(self, t):
        i = int(np.clip(np.searchsorted(self.knots_t, t) - 1, 1, len(self.knots_t) - 3))
        t0, t1 = self.knots_t[i], self.knots_t[i + 1]
        s = (t - t0) / (t1 - t0)
        p0, p1, p2, p3 = self.knots_q[i - 1], self.knots_q[i], self.knots_q[i + 1], self.knots_q[i + 2]
        q = 0.5 * ((2 * p1) + (-p0 + p2) * s + (2 * p0 - 5 * p1 + 4 * p2 - p3) * s ** 2
                   + (-p0 + 3 * p1 - 3 * p2 + p3) * s ** 3)
        dq = 0.5 * ((-p0 + p2) + 2 * (2 * p0 - 5 * p1 + 4 * p2 - p3) * s
                    + 3 * (-p0 + 3 * p1 - 3 * p2 + p3) * s ** 2) / (t1 - t0)
        return q, dq


def features(qpos_err, qvel, qpos, ref_vel):
    return np.concatenate([qpos_err, qvel, np.sin(qpos), np.cos(qpos), ref_vel, [1.0]])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--effect", action="append", default=[])
    ap.add_argument("--controller", choices=["pd", "learned"], default="pd")
    ap.add_argument("--episodes", type=int, default=24)
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--fps", type=float, default=50.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--positions-only", action="store_true")
    ap.add_argument("--quantize", type=float, default=0.0, help="encoder resolution (rad|m)")
    ap.add_argument("--process-noise", type=float, default=1.0,
                    help="scale of the per-frame random generalised force")
    ap.add_argument("--truth")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    effects = []
    for e in a.effect:
        head, v = e.split("=")
        n, t = head.split(":", 1)
        effects.append((n, t, float(v)))
    plant = Plant(a.scene, effects)
    nominal = mujoco.MjModel.from_xml_path(a.scene)
    nd = mujoco.MjData(nominal)
    m, d = plant.m, plant.d
    skip = int(round(1.0 / (a.fps * m.opt.timestep)))
    assert abs(skip * m.opt.timestep * a.fps - 1) < 1e-9, "fps must divide the timestep"
    joints = hinge_slide(m)
    jn = [mujoco.mj_id2name(m, OBJ.mjOBJ_JOINT, j) for j in joints]
    qa = np.array([m.jnt_qposadr[j] for j in joints])
    va = np.array([m.jnt_dofadr[j] for j in joints])
    act_joint = [int(m.actuator_trnid[u, 0]) for u in range(m.nu)]
    act_col = [joints.index(j) for j in act_joint]
    names = [f"qpos:{n}" for n in jn] + ([] if a.positions_only else [f"qvel:{n}" for n in jn])
    pos_sd = np.exp(rng.uniform(np.log(5e-5), np.log(8e-4), len(jn)))
    vel_sd = np.exp(rng.uniform(np.log(2e-3), np.log(3e-2), len(jn)))
    # Process noise: a generalised force per dof, relative to the dof's inertia.
    mujoco.mj_forward(nominal, nd)
    full = np.zeros((nominal.nv, nominal.nv))
    mujoco.mj_fullM(nominal, nd, full)
    proc_sd = a.process_noise * 0.01 * np.diag(full) * a.fps  # ≈ 0.01 rad/s per frame
    lo = np.array([m.jnt_range[j][0] if m.jnt_limited[j] else -1.0 for j in joints])
    hi = np.array([m.jnt_range[j][1] if m.jnt_limited[j] else 1.0 for j in joints])
    ctrl_lo, ctrl_hi = m.actuator_ctrlrange[:, 0], m.actuator_ctrlrange[:, 1]
    kp = 40.0 * np.diag(full)[[va[c] for c in act_col]]
    kd = 2.0 * np.sqrt(kp * np.diag(full)[[va[c] for c in act_col]])

    def expert(q_true, v_true, q_ref, v_ref):
        nd.qpos[:] = d.qpos
        nd.qvel[:] = 0.0
        mujoco.mj_forward(nominal, nd)  # gravity compensation at the TRUE state
        u = np.zeros(m.nu)
        for k, c in enumerate(act_col):
            tau = kp[k] * (q_ref[k] - q_true[c]) + kd[k] * (v_ref[k] - v_true[c]) + nd.qfrc_bias[va[c]]
            u[k] = tau / (nominal.actuator_gear[k, 0] * nominal.actuator_gainprm[k, 0])
        return np.clip(u, ctrl_lo, ctrl_hi)

    def rollout(policy, record):
        mujoco.mj_resetData(m, d)
        span = hi - lo
        for c, j in enumerate(joints):
            free = (c not in act_col)
            d.qpos[qa[c]] = 0.0 if free else rng.uniform(lo[c] + 0.3 * span[c], hi[c] - 0.3 * span[c])
        mujoco.mj_forward(m, d)
        refs = [Reference(lo[c] + 0.25 * span[c], hi[c] - 0.25 * span[c], a.frames / a.fps, rng)
                for c in act_col]
        # Zero-filled buffers: nothing commanded before the recording; a delayed sensor
        # reads 0 until its first value arrives.
        pending = []  # (due time, actuator, value)
        applied = np.zeros(m.nu)
        readings = []  # (time, true reading)
        obs, acts, X, Y = [], [], [], []
        for f in range(a.frames):
            t = f / a.fps
            q_true, v_true = d.qpos[qa].copy(), d.qvel[va].copy()
            true = np.concatenate([q_true, v_true])
            readings.append((d.time, true))
            seen = true.copy()
            for kind, col, value in plant.sensor:
                k = [f"qpos:{n}" for n in jn].index(col) if col.startswith("qpos:") else \
                    len(jn) + jn.index(col[5:])
                if kind == "sensor_bias":
                    seen[k] += value
                else:
                    old = [r for tm, r in readings if tm <= d.time - value + 1e-12]
                    seen[k] = old[-1][k] if old else 0.0
            seen[: len(jn)] += pos_sd * rng.standard_normal(len(jn))
            seen[len(jn):] += vel_sd * rng.standard_normal(len(jn))
            if a.quantize > 0:
                seen[: len(jn)] = np.round(seen[: len(jn)] / a.quantize) * a.quantize
            qr, vr = zip(*[r(t) for r in refs])
            qr, vr = np.array(qr), np.array(vr)
            u = policy(q_true, v_true, seen, qr, vr)
            if record is not None:
                X.append(features(qr - seen[: len(jn)][act_col], seen[len(jn):],
                                  seen[: len(jn)], vr))
                Y.append(expert(q_true, v_true, qr, vr))
            row = seen if not a.positions_only else seen[: len(jn)]
            obs.append(row)
            acts.append(u.copy())
            force = proc_sd * rng.standard_normal(m.nv)
            for s in range(skip):
                for k in range(m.nu):
                    pending.append((d.time + plant.cmd_delay[k], k, u[k]))
                for due, k, v in pending:
                    if due <= d.time + 1e-12:
                        applied[k] = v
                pending = [p for p in pending if p[0] > d.time + 1e-12]
                d.ctrl[:] = applied
                d.qfrc_applied[:] = force + plant.extra_torque()
                mujoco.mj_step(m, d)
                readings.append((d.time, np.concatenate([d.qpos[qa], d.qvel[va]])))
        return np.array(obs), np.array(acts), X, Y

    policy_w = None
    if a.controller == "learned":
        X, Y = [], []
        for _ in range(40):
            _, _, x, y = rollout(lambda qt, vt, s, qr, vr: expert(qt, vt, qr, vr), record=True)
            X += x
            Y += y
        X, Y = np.array(X), np.array(Y)
        policy_w = np.linalg.solve(X.T @ X + 1e-3 * np.eye(X.shape[1]), X.T @ Y)

    def act(qt, vt, seen, qr, vr):
        if policy_w is None:
            return expert(qt, vt, qr, vr)
        q, v = seen[: len(jn)], seen[len(jn):]
        return np.clip(features(qr - q[act_col], v, q, vr) @ policy_w, ctrl_lo, ctrl_hi)

    episodes = []
    for _ in range(a.episodes):
        o, u, _, _ = rollout(act, None)
        episodes.append({"observation.state": o, "action": u})
    act_names = [f"ctrl:{mujoco.mj_id2name(m, OBJ.mjOBJ_ACTUATOR, k)}" for k in range(m.nu)]
    lerobot.write_dataset(a.out, a.fps, {"observation.state": names, "action": act_names},
                          episodes, robot_type="gen_b:" + os.path.basename(a.scene))
    if a.truth:
        with open(a.truth, "w") as fh:
            json.dump([{"effect": n, "target": t, "value": v} for n, t, v in effects], fh)


if __name__ == "__main__":
    main()
