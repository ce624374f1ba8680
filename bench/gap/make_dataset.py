#!/usr/bin/env python3
"""Generates a "real" dataset for the sim-to-real gap benchmark: rollouts of a feedback
controller on an MJCF scene with one or more hidden effects injected, written as a LeRobot
v3.0 dataset. Uses only the `mujoco` wheel, numpy and pyarrow — no effect implementation is
shared with closedloop's Rust diagnosis.

Controller: every actuator that drives a hinge or slide joint tracks a smooth random target
(a sum of three sinusoids of 0.1-0.8 Hz inside the joint's range, plus a chirp on one
joint per episode) from the *reported* observations (noise, bias and delay included), as a
real robot's controller would: position-type actuators get the target as their command;
force-type actuators a PD torque (1.5 Hz bandwidth, critically damped, from the joint's
inertia at the start) plus gravity compensation computed with the *nominal* model at the
observed joint positions, clipped to their control range. The command is computed at the
control rate and held for one frame.

Effects (names as in closedloop's library; values in SI units, "total" values replace the
nominal, scales multiply it):
    actuator_delay      s      commands reach the actuator this much later
    actuator_gain       scale  actuator gain x value (a position servo's kp: gainprm[0] and
                               biasprm[1] together)
    actuator_deadzone   cmd    |u| <= d gives 0, otherwise u - sign(u) d
    actuator_saturation N·m/N  |gear x actuator force| <= value
    joint_friction      N·m    dof_frictionloss = value (total)
    joint_damping       N·m·s/rad  dof_damping = value (total)
    joint_armature      kg·m²  dof_armature = value (total)
    body_mass           scale  body mass and inertia x value
    contact_friction    1      geom sliding friction = value (total)
    sensor_bias         obs    the observed dimension reads value too high
    sensor_delay        s      the observed dimension reads its value from value s ago
Out of the library (the diagnosis must answer "unexplained"):
    joint_spring        N·m/rad  jnt_stiffness = value (spring towards qpos0)

Usage:
    python make_dataset.py --scene scenes/x.xml --out DIR --effect joint_friction:elbow=0.3 \\
        [--effect ...] [--episodes 20] [--steps 150] [--fps 50] [--seed 0] [--truth FILE]
"""

import argparse
import json
import os
import sys

import mujoco
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lerobot  # noqa: E402

MODEL_EFFECTS = {"actuator_gain", "actuator_saturation", "joint_friction", "joint_damping",
                 "joint_armature", "body_mass", "contact_friction", "joint_spring"}
COMMAND_EFFECTS = {"actuator_delay", "actuator_deadzone"}
SENSOR_EFFECTS = {"sensor_bias", "sensor_delay"}
# mujoco's enums are pybind11 enums: compare model arrays with their int values.
HINGE, SLIDE = int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)
TRN_JOINT = int(mujoco.mjtTrn.mjTRN_JOINT)
BIAS_AFFINE = int(mujoco.mjtBias.mjBIAS_AFFINE)


def parse_effect(text):
    """`name:target=value` -> (name, target, value)."""
    head, value = text.split("=")
    name, target = head.split(":", 1)
    known = MODEL_EFFECTS | COMMAND_EFFECTS | SENSOR_EFFECTS
    if name not in known:
        raise SystemExit(f"unknown effect {name!r}; known: {sorted(known)}")
    return name, target, float(value)


def ids(m, objtype, target, count):
    """Element ids named `target`, or all of them for "all"."""
    if target == "all":
        return list(range(count))
    i = mujoco.mj_name2id(m, objtype, target)
    if i < 0:
        raise SystemExit(f"no element {target!r} of type {objtype}")
    return [i]


def inject_model(m, name, target, value):
    J, A, B, G = (mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR,
                  mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM)
    if name == "actuator_gain":
        for a in ids(m, A, target, m.nu):
            # A position servo's gain is its stiffness kp, which MuJoCo keeps in both
            # gainprm[0] and biasprm[1] = -kp: a gain error scales both.
            servo = (m.actuator_biastype[a] == BIAS_AFFINE
                     and m.actuator_biasprm[a, 1] == -m.actuator_gainprm[a, 0])
            m.actuator_gainprm[a, 0] *= value
            if servo:
                m.actuator_biasprm[a, 1] *= value
    elif name == "actuator_saturation":
        for a in ids(m, A, target, m.nu):
            lim = value / abs(m.actuator_gear[a, 0])
            m.actuator_forcelimited[a] = 1
            m.actuator_forcerange[a] = [-lim, lim]
    elif name in ("joint_friction", "joint_damping", "joint_armature"):
        field = {"joint_friction": m.dof_frictionloss, "joint_damping": m.dof_damping,
                 "joint_armature": m.dof_armature}[name]
        for j in ids(m, J, target, m.njnt):
            field[m.jnt_dofadr[j]] = value
    elif name == "joint_spring":
        for j in ids(m, J, target, m.njnt):
            m.jnt_stiffness[j] = value
            m.qpos_spring[m.jnt_qposadr[j]] = m.qpos0[m.jnt_qposadr[j]]
    elif name == "body_mass":
        for b in ids(m, B, target, m.nbody):
            m.body_mass[b] *= value
            m.body_inertia[b] *= value
    elif name == "contact_friction":
        for g in ids(m, G, target, m.ngeom):
            m.geom_friction[g, 0] = value


def observation_names(m):
    """qpos/qvel of every hinge and slide joint, and the x, y of every free-moving body
    whose joints are all slides/hinges not driven by an actuator (pushed objects)."""
    names = []
    driven = {m.actuator_trnid[a, 0] for a in range(m.nu)
              if m.actuator_trntype[a] == TRN_JOINT}
    joints = [j for j in range(m.njnt)
              if m.jnt_type[j] in (HINGE, SLIDE)]
    for j in joints:
        names.append(f"qpos:{mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)}")
    for j in joints:
        names.append(f"qvel:{mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)}")
    return names, [j for j in joints if j in driven]


def read(m, d, names):
    out = np.empty(len(names))
    for k, n in enumerate(names):
        kind, joint = n.split(":", 1)
        j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, joint)
        out[k] = d.qpos[m.jnt_qposadr[j]] if kind == "qpos" else d.qvel[m.jnt_dofadr[j]]
    return out


class Targets:
    """Smooth random joint targets inside each driven joint's range."""

    def __init__(self, m, joints, rng, chirp_joint):
        self.lo, self.hi, self.terms = [], [], []
        for j in joints:
            lo, hi = (m.jnt_range[j] if m.jnt_limited[j] else (-1.5, 1.5))
            span = hi - lo
            lo, hi = lo + 0.15 * span, hi - 0.15 * span
            centre = rng.uniform(lo + 0.3 * (hi - lo), hi - 0.3 * (hi - lo))
            amp = rng.uniform(0.03, 0.08, 3) * (hi - lo)
            freq = rng.uniform(0.1, 0.8, 3)
            phase = rng.uniform(0, 2 * np.pi, 3)
            self.lo.append(lo), self.hi.append(hi)
            self.terms.append((centre, amp, freq, phase))
        self.chirp = chirp_joint

    def __call__(self, t):
        q = []
        for k, (c, a, f, p) in enumerate(self.terms):
            v = c + np.sum(a * np.sin(2 * np.pi * f * t + p))
            if k == self.chirp:
                v += 0.05 * (self.hi[k] - self.lo[k]) * np.sin(2 * np.pi * (0.2 + 0.4 * t) * t)
            q.append(np.clip(v, self.lo[k], self.hi[k]))
        return np.array(q)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--effect", action="append", default=[])
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--fps", type=float, default=50.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--qpos-noise", type=float, default=2e-4, help="rad or m (std)")
    ap.add_argument("--qvel-noise", type=float, default=5e-3, help="rad/s or m/s (std)")
    ap.add_argument("--initial-state", action="store_true",
                    help="store each episode's full initial qpos/qvel in the episode table "
                         "(initial_qpos, initial_qvel); otherwise it starts at rest at its "
                         "first observed joint positions")
    ap.add_argument("--truth", help="where to write the injected effects (JSON), kept out of "
                    "the dataset so the diagnosis never sees them")
    a = ap.parse_args()

    m = mujoco.MjModel.from_xml_path(a.scene)
    nominal = mujoco.MjModel.from_xml_path(a.scene)
    dn = mujoco.MjData(nominal)
    skip = 1.0 / (a.fps * m.opt.timestep)
    if abs(skip - round(skip)) > 1e-9:
        raise SystemExit(f"--fps {a.fps} does not divide the timestep {m.opt.timestep}")
    skip = int(round(skip))
    effects = [parse_effect(e) for e in a.effect]
    for name, target, value in effects:
        if name in MODEL_EFFECTS:
            inject_model(m, name, target, value)
    d = mujoco.MjData(m)
    mujoco.mj_setConst(m, d)
    names, driven = observation_names(m)
    act_of = {}
    for act in range(m.nu):
        if m.actuator_trntype[act] == TRN_JOINT and m.actuator_trnid[act, 0] in driven:
            act_of[act] = driven.index(m.actuator_trnid[act, 0])
    act_names = [f"ctrl:{mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i)}" for i in range(m.nu)]
    # Per actuator: command delay (s) and deadzone (command units).
    delay, deadzone = np.zeros(m.nu), np.zeros(m.nu)
    for n, t, v in effects:
        if n in COMMAND_EFFECTS:
            for act in range(m.nu):
                if t in ("all", act_names[act][5:]):
                    (delay if n == "actuator_delay" else deadzone)[act] = v
    rng = np.random.default_rng(a.seed)
    n_q = len(names) // 2
    episodes, initial = [], []
    for ep in range(a.episodes):
        # A start without contacts (e.g. the arm inside a pushed object), up to 50 draws.
        for _ in range(50):
            mujoco.mj_resetData(m, d)
            targets = Targets(m, driven, rng, chirp_joint=ep % max(1, len(driven)))
            q0 = targets(0.0)
            for k, j in enumerate(driven):
                d.qpos[m.jnt_qposadr[j]] = q0[k]
            mujoco.mj_forward(m, d)
            if d.ncon == 0 or all(d.contact[c].dist > -1e-4 for c in range(d.ncon)):
                break
        initial.append((d.qpos.copy(), d.qvel.copy()))
        dn.qpos[:] = d.qpos
        mujoco.mj_forward(nominal, dn)
        full = np.zeros((nominal.nv, nominal.nv))
        mujoco.mj_fullM(nominal, dn, full)
        omega = 2 * np.pi * 1.5
        inertia = {act: full[m.jnt_dofadr[driven[k]], m.jnt_dofadr[driven[k]]]
                   for act, k in act_of.items()}
        pending = []  # (apply_at_time, actuator, command)
        history = []  # (time, true observation) per physics step, for sensor delays
        obs_rows, act_rows = [], []
        ctrl = np.zeros(m.nu)
        for step in range(a.steps):
            true = read(m, d, names)
            history.append((d.time, true))
            seen = true.copy()
            for n, t, v in effects:
                cols = [k for k, nm in enumerate(names) if t in ("all", nm)]
                if n == "sensor_delay":
                    past = [h for h in history if h[0] <= d.time - v + 1e-12]
                    src = past[-1][1] if past else history[0][1]
                    seen[cols] = src[cols]
                elif n == "sensor_bias":
                    seen[cols] += v
            seen[:n_q] += rng.normal(0, a.qpos_noise, n_q)
            seen[n_q:] += rng.normal(0, a.qvel_noise, len(names) - n_q)
            goal = targets(step / a.fps)
            # The controller's model: nominal dynamics at the observed joint positions.
            for k, j in enumerate(driven):
                dn.qpos[nominal.jnt_qposadr[j]] = seen[k]
                dn.qvel[nominal.jnt_dofadr[j]] = 0.0
            mujoco.mj_forward(nominal, dn)
            cmd = np.zeros(m.nu)
            for act, k in act_of.items():
                lo, hi = m.actuator_ctrlrange[act] if m.actuator_ctrllimited[act] else (-1.0, 1.0)
                position = (m.actuator_biastype[act] == BIAS_AFFINE
                            and m.actuator_biasprm[act, 1] < 0)
                if position:
                    cmd[act] = np.clip(goal[k], lo, hi)
                else:
                    err, vel = goal[k] - seen[k], seen[n_q + k]
                    dof = m.jnt_dofadr[driven[k]]
                    tau = inertia[act] * (omega ** 2 * err - 2 * omega * vel) + dn.qfrc_bias[dof]
                    per_cmd = nominal.actuator_gear[act, 0] * nominal.actuator_gainprm[act, 0]
                    cmd[act] = np.clip(tau / per_cmd, lo, hi)
            obs_rows.append(seen)
            act_rows.append(cmd.copy())
            # What reaches each actuator: the command through its deadzone, `delay` late.
            applied = cmd.copy()
            for act in range(m.nu):
                if deadzone[act] > 0:
                    u = applied[act]
                    applied[act] = np.sign(u) * max(abs(u) - deadzone[act], 0.0)
            if step == 0:
                # Before recording, the robot held its first command at rest.
                ctrl = applied.copy()
            for _ in range(skip):
                for act in range(m.nu):
                    if delay[act] > 0:
                        pending.append((d.time + delay[act], act, applied[act]))
                    else:
                        ctrl[act] = applied[act]
                for due, act, u in pending:
                    if due <= d.time + 1e-12:
                        ctrl[act] = u
                pending = [p for p in pending if p[0] > d.time + 1e-12]
                d.ctrl[:] = ctrl
                mujoco.mj_step(m, d)
                history.append((d.time, read(m, d, names)))
        episodes.append({"observation.state": np.array(obs_rows), "action": np.array(act_rows)})
    extra = None
    if a.initial_state:
        extra = {"initial_qpos": [q for q, _ in initial], "initial_qvel": [v for _, v in initial]}
    lerobot.write_dataset(a.out, a.fps, {"observation.state": names, "action": act_names},
                          episodes, robot_type=os.path.basename(a.scene), episode_columns=extra)
    if a.truth:
        with open(a.truth, "w") as f:
            json.dump([{"effect": n, "target": t, "value": v} for n, t, v in effects], f)


if __name__ == "__main__":
    main()
