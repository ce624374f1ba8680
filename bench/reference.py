#!/usr/bin/env python3
"""Python `mujoco` reference for `closedloop bench` (same workloads as closedloop-sim's bench.rs).

sim:    B rollouts of T steps from the model's initial state with the control
        u[b, t, i] = 0.5 sin(0.37 t + 1.3 i + 0.11 b), state (mjSTATE_FULLPHYSICS) and sensordata
        recorded after every step; timed as a per-step Python loop and as `mujoco.rollout`
        (one MjData per thread).
render: frames of W x H from a named camera with mujoco.Renderer on EGL, stepping between frames.

Prints one JSON object on stdout.
"""
import argparse
import json
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from mujoco import rollout  # noqa: E402

FULLPHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS


def controls(b, t, nu):
    tt = np.arange(t)[None, :, None]
    bb = np.arange(b)[:, None, None]
    uu = np.arange(nu)[None, None, :]
    return 0.5 * np.sin(0.37 * tt + 1.3 * uu + 0.11 * bb)


def bench_sim(args):
    m = mujoco.MjModel.from_xml_path(args.scene)
    d = mujoco.MjData(m)
    nstate = mujoco.mj_stateSize(m, FULLPHYSICS)
    ctrl = controls(args.rollouts, args.steps, m.nu)
    out = {}
    # per-step loop (one thread)
    state = np.empty((args.rollouts, args.steps, nstate))
    sens = np.empty((args.rollouts, args.steps, m.nsensordata))
    t0 = time.perf_counter()
    for b in range(args.rollouts):
        mujoco.mj_resetData(m, d)
        for t in range(args.steps):
            d.ctrl[:] = ctrl[b, t]
            mujoco.mj_step(m, d)
            mujoco.mj_getState(m, d, state[b, t], FULLPHYSICS)
            sens[b, t] = d.sensordata
    dt = time.perf_counter() - t0
    out["loop_1"] = args.rollouts * args.steps / dt
    # mujoco.rollout with 1 and N threads
    mujoco.mj_resetData(m, d)
    init = np.empty(nstate)
    mujoco.mj_getState(m, d, init, FULLPHYSICS)
    init = np.tile(init, (args.rollouts, 1))
    for threads in args.threads:
        datas = [mujoco.MjData(m) for _ in range(threads)]
        rollout.rollout(m, datas, init, ctrl[:, :10], persistent_pool=False)  # warm-up
        best = float("inf")
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            rollout.rollout(m, datas, init, ctrl)
            best = min(best, time.perf_counter() - t0)
        out[f"rollout_{threads}"] = args.rollouts * args.steps / best
    print(json.dumps({"mujoco": mujoco.__version__, "steps_per_s": out}))


def bench_render(args):
    m = mujoco.MjModel.from_xml_path(args.scene)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    r = mujoco.Renderer(m, args.height, args.width)
    r.update_scene(d, camera=args.camera)
    r.render()
    ctrl = controls(1, args.frames, m.nu)[0]
    t0 = time.perf_counter()
    acc = 0
    for t in range(args.frames):
        d.ctrl[:] = ctrl[t]
        mujoco.mj_step(m, d)
        r.update_scene(d, camera=args.camera)
        img = r.render()
        acc += int(img[args.height // 2, args.width // 2, 0])
    dt = time.perf_counter() - t0
    print(json.dumps({"mujoco": mujoco.__version__, "frames_per_s": args.frames / dt, "checksum": acc}))


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("sim")
    s.add_argument("--scene", required=True)
    s.add_argument("--rollouts", type=int, default=64)
    s.add_argument("--steps", type=int, default=1000)
    s.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    s.add_argument("--repeats", type=int, default=3)
    r = sub.add_parser("render")
    r.add_argument("--scene", required=True)
    r.add_argument("--camera", required=True)
    r.add_argument("--width", type=int, default=128)
    r.add_argument("--height", type=int, default=128)
    r.add_argument("--frames", type=int, default=200)
    args = p.parse_args()
    bench_sim(args) if args.cmd == "sim" else bench_render(args)


if __name__ == "__main__":
    main()
