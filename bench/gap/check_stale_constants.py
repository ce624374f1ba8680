#!/usr/bin/env python3
"""Why a generator must call mj_setConst after scaling a mass: a free puck on the pusher
scene (scenes/gap_push_v1.xml), pushed by twice its sliding friction force for 0.5 s.

A nominal puck and a consistently heavier one (mass and inertia x1.68, then mj_setConst)
reach the same speed, as physics says (net acceleration mu*g either way); the heavier puck
whose derived constants (body_invweight0, which sets each contact's softness) were left
at the light puck's slides with a fraction of its friction. Prints the three speeds.

Usage: .venv/bin/python bench/gap/check_stale_constants.py
"""

import os

import mujoco

SCENE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenes", "gap_push_v1.xml")


def speed_after_push(scale, set_const):
    m = mujoco.MjModel.from_xml_path(SCENE)
    b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "puck")
    m.body_mass[b] *= scale
    m.body_inertia[b] *= scale
    d = mujoco.MjData(m)
    if set_const:
        mujoco.mj_setConst(m, d)
    d.qpos[0] = 1.4  # the arm swung away from the puck
    for _ in range(2000):  # settle on the table
        mujoco.mj_step(m, d)
    x = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "puck_x")
    d.qfrc_applied[m.jnt_dofadr[x]] = 2.0 * 0.3 * m.body_mass[b] * 9.81
    for _ in range(int(0.5 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    return d.qvel[m.jnt_dofadr[x]]


if __name__ == "__main__":
    for label, scale, sc in [("nominal puck", 1.0, True), ("1.68x puck, mj_setConst", 1.68, True),
                             ("1.68x puck, stale constants", 1.68, False)]:
        print(f"{label:30s} {speed_after_push(scale, sc):.3f} m/s after 0.5 s")
