#!/usr/bin/env python3
"""The sim-to-real gap benchmark: draws hidden effects (effect, target, magnitude) from a
seed, generates a "real" dataset for each with make_dataset.py (the mujoco wheel, no code
shared with the Rust diagnosis), runs `closedloop gap diagnose` without telling it, and
scores the verdict against the withheld truth.

Scores per case: effect named first, target right, magnitude error (relative, on the
value as the library defines it: totals for friction/damping/armature/saturation, scales
for gain/mass), held-out shrink; for effects outside the library (a joint spring) the
verdict must be "unexplained" with the spring's joint as the top localised dimension; for
pairs both effects must be found; for nominal data the verdict must be "no gap".

Magnitudes are drawn relative to sizes measured on a nominal dataset of the same scene
(command RMS and peaks per actuator), so the harness holds no table of answers.

Usage:
    python bench/gap/run_bench.py [--seed 0] [--cases 24] [--episodes 20] [--steps 150]
        [--bin target/debug/closedloop] [--work /tmp/gap-bench] [--out docs/results/gap]
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np
import pyarrow.parquet as pq

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

SCENES = {
    "arm": {
        "path": "scenes/gap_arm_v1.xml",
        "actuators": ["shoulder_yaw", "shoulder_pitch", "elbow"],
        # Joints whose position the dynamics can see (a bias on the vertical yaw axis
        # changes nothing the data shows: gravity does not depend on it).
        "bias_joints": ["shoulder_pitch", "elbow"],
        "bodies": ["upper", "fore", "tool"],
        "geoms": [],
        "damping": 0.2, "armature": 0.01, "spring": (2.0, 5.0),
    },
    "pendubot": {
        "path": "scenes/gap_pendubot_v1.xml",
        "actuators": ["shoulder"],
        "bias_joints": ["shoulder", "elbow"],
        "bodies": ["upper", "lower"],
        "geoms": [],
        "damping": 0.02, "armature": 0.002, "spring": (0.3, 0.8),
    },
    "push": {
        "path": "scenes/gap_push_v1.xml",
        "actuators": ["shoulder", "elbow"],
        "bias_joints": ["shoulder", "elbow"],
        "bodies": ["link1", "link2", "puck"],
        "geoms": ["puck", "table"],
        "damping": 0.1, "armature": 0.005, "spring": (0.5, 1.5),
    },
}

# The case plan: (scene, kind) cycled; targets and magnitudes come from the seed.
PLAN = [
    ("arm", "actuator_delay"), ("arm", "actuator_gain"), ("arm", "actuator_deadzone"),
    ("arm", "actuator_saturation"), ("arm", "joint_friction"), ("arm", "joint_damping"),
    ("arm", "joint_armature"), ("arm", "body_mass"), ("arm", "sensor_bias"),
    ("arm", "sensor_delay"), ("arm", "joint_spring"), ("arm", "pair"),
    ("push", "contact_friction"), ("push", "joint_friction"), ("push", "body_mass"),
    ("push", "actuator_gain"), ("push", "actuator_delay"), ("push", "sensor_bias"),
    ("push", "joint_spring"), ("push", "pair"), ("arm", "pair"), ("push", "contact_friction"),
    ("arm", "none"), ("push", "none"),
]
# Generator B (gen_b.py, written apart from make_dataset.py): (scene, kind, options).
# Options: controller, fps, frames, positions-only, quantisation; every B dataset has
# process noise, per-dimension noise levels drawn per dataset and zero-filled delay
# buffers. The pendubot is under-actuated (passive elbow).
ARM_B = {"controller": "learned", "fps": 50, "frames": 150, "positions_only": True, "quantize": 0.0015}
PUSH_B = {"controller": "pd", "fps": 25, "frames": 150, "positions_only": False, "quantize": 0}
PEND_B = {"controller": "pd", "fps": 100, "frames": 150, "positions_only": False, "quantize": 0}
PLAN_B = [
    ("arm", "actuator_delay", ARM_B), ("arm", "joint_friction", ARM_B), ("arm", "body_mass", ARM_B),
    ("arm", "actuator_gain", ARM_B), ("arm", "cogging", ARM_B), ("arm", "none", ARM_B),
    ("push", "body_mass_puck", PUSH_B), ("push", "contact_friction", PUSH_B),
    ("push", "joint_damping", PUSH_B), ("push", "sensor_delay_qpos", PUSH_B), ("push", "none", PUSH_B),
    ("pendubot", "passive_friction", PEND_B), ("pendubot", "passive_damping", PEND_B),
    ("pendubot", "actuator_delay", PEND_B), ("pendubot", "body_mass", PEND_B),
    ("pendubot", "drag", PEND_B), ("pendubot", "none", PEND_B),
]
OUT_OF_LIBRARY = {"joint_spring", "cogging", "drag"}
PAIR_KINDS = ["joint_friction", "actuator_delay", "body_mass", "actuator_gain", "sensor_bias"]


def run(cmd, **kw):
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{r.stderr[-3000:]}")
    return r


def make(scene, out, effects, seed, a):
    cmd = [sys.executable, os.path.join(HERE, "make_dataset.py"), "--scene", SCENES[scene]["path"],
           "--out", out, "--seed", str(seed), "--episodes", str(a.episodes), "--steps", str(a.steps)]
    for e in effects:
        cmd += ["--effect", f"{e['effect']}:{e['target']}={e['value']}"]
    run(cmd)


def make_b(scene, out, effects, seed, opts, a):
    cmd = [sys.executable, os.path.join(HERE, "gen_b.py"), "--scene", SCENES[scene]["path"],
           "--out", out, "--seed", str(seed), "--episodes", str(a.episodes_b),
           "--frames", str(opts["frames"]), "--fps", str(opts["fps"]),
           "--controller", opts["controller"]]
    if opts["positions_only"]:
        cmd.append("--positions-only")
    if opts["quantize"]:
        cmd += ["--quantize", str(opts["quantize"])]
    for e in effects:
        cmd += ["--effect", f"{e['effect']}:{e['target']}={e['value']}"]
    run(cmd)


def command_sizes(path):
    """RMS and peak |command| per actuator of a dataset (gear 1 motors in both scenes)."""
    files = [os.path.join(dp, f) for dp, _, fs in os.walk(os.path.join(path, "data")) for f in fs
             if f.endswith(".parquet")]
    u = np.concatenate([np.array(pq.read_table(f).column("action").to_pylist()) for f in files])
    return np.sqrt((u ** 2).mean(0)), np.abs(u).max(0)


def draw(rng, scene, kind, sizes):
    s = SCENES[scene]
    rms, peak = sizes[scene]
    acts = s["actuators"]
    pick = lambda xs: xs[int(rng.integers(len(xs)))]  # noqa: E731
    if kind == "actuator_delay":
        return [{"effect": kind, "target": pick(acts), "value": round(rng.uniform(0.015, 0.05), 4)}]
    if kind == "actuator_gain":
        v = rng.uniform(0.6, 0.8) if rng.random() < 0.5 else rng.uniform(1.25, 1.5)
        return [{"effect": kind, "target": pick(acts), "value": round(v, 3)}]
    if kind == "actuator_deadzone":
        i = int(rng.integers(len(acts)))
        return [{"effect": kind, "target": acts[i], "value": round(rng.uniform(0.15, 0.35) * rms[i], 4)}]
    if kind == "actuator_saturation":
        i = int(rng.integers(len(acts)))
        return [{"effect": kind, "target": acts[i], "value": round(rng.uniform(0.4, 0.7) * peak[i], 4)}]
    if kind == "joint_friction":
        i = int(rng.integers(len(acts)))
        return [{"effect": kind, "target": acts[i], "value": round(rng.uniform(0.15, 0.4) * rms[i], 4)}]
    if kind == "joint_damping":
        return [{"effect": kind, "target": pick(acts),
                 "value": round(s["damping"] * rng.uniform(2.5, 6.0), 4)}]
    if kind == "joint_armature":
        return [{"effect": kind, "target": pick(acts),
                 "value": round(s["armature"] * rng.uniform(4.0, 10.0), 4)}]
    if kind == "body_mass":
        v = rng.uniform(1.4, 2.0) if rng.random() < 0.6 else rng.uniform(0.5, 0.7)
        return [{"effect": kind, "target": pick(s["bodies"]), "value": round(v, 3)}]
    if kind == "contact_friction":
        return [{"effect": kind, "target": pick(s["geoms"]), "value": round(rng.uniform(0.5, 0.9), 3)}]
    if kind == "sensor_bias":
        v = rng.uniform(0.02, 0.05) * (1 if rng.random() < 0.5 else -1)
        return [{"effect": kind, "target": f"qpos:{pick(s['bias_joints'])}", "value": round(v, 4)}]
    if kind == "sensor_delay":
        dim = f"{'qpos' if rng.random() < 0.5 else 'qvel'}:{pick(acts)}"
        return [{"effect": kind, "target": dim, "value": round(rng.uniform(0.02, 0.06), 4)}]
    if kind == "joint_spring":
        lo, hi = s["spring"]
        return [{"effect": kind, "target": pick(acts), "value": round(rng.uniform(lo, hi), 3)}]
    if kind == "pair":
        k1, k2 = rng.choice([k for k in PAIR_KINDS], 2, replace=False)
        a, b = draw(rng, scene, str(k1), sizes)[0], draw(rng, scene, str(k2), sizes)[0]
        return [a, b]
    if kind == "body_mass_puck":
        return [{"effect": "body_mass", "target": "puck", "value": round(rng.uniform(1.5, 2.5), 3)}]
    if kind == "sensor_delay_qpos":
        return [{"effect": "sensor_delay", "target": f"qpos:{pick(acts)}",
                 "value": round(rng.uniform(0.03, 0.08), 4)}]
    if kind == "passive_friction":
        return [{"effect": "joint_friction", "target": "elbow", "value": round(rng.uniform(0.02, 0.05), 4)}]
    if kind == "passive_damping":
        return [{"effect": "joint_damping", "target": "elbow", "value": round(rng.uniform(0.06, 0.15), 4)}]
    if kind == "cogging":
        i = int(rng.integers(len(acts)))
        return [{"effect": kind, "target": acts[i], "value": round(rng.uniform(0.3, 0.6) * rms[i], 4)}]
    if kind == "drag":
        return [{"effect": kind, "target": "elbow", "value": round(rng.uniform(0.02, 0.04), 4)}]
    if kind == "none":
        return []
    raise ValueError(kind)


def score(truth, kind, rep):
    v = rep["verdict"]
    found = v["effects"]
    joints = rep["where"].get("joints") or []
    row = {"explained": v["explained"], "shrink": v["heldout_shrink"],
           "excess_shrink": v["excess_shrink"], "ratio": v["residual_over_noise"],
           "elapsed_s": rep["elapsed_s"], "found": found, "closest": v["closest"],
           "alternatives": v.get("alternatives", []), "identified": v.get("identified", True),
           "p_corrected": (v.get("test", {}).get("corrected") or {}).get("p_value"),
           "p_nominal": (v.get("test", {}).get("nominal") or {}).get("p_value"),
           "top_dim": rep["where"]["dims"][0]["name"] if rep["where"]["dims"] else None,
           "top_joint": joints[0]["name"] if joints else None}
    if kind == "none":
        row["pass"] = v["explained"] and not found
        return row
    if truth and truth[0]["effect"] in OUT_OF_LIBRARY:
        joint = truth[0]["target"]
        row["top_dim_ok"] = row["top_dim"] in (f"qpos:{joint}", f"qvel:{joint}")
        row["top_joint_ok"] = row["top_joint"] == joint
        row["pass"] = (not v["explained"]) and (row["top_joint_ok"] or row["top_dim_ok"])
        return row
    # Ranking is judged on the closest effects (what the tool names first, explained or
    # not) and, where the verdict says the data cannot tell them apart, its alternatives;
    # passing also needs the verdict "explained".
    named = v["closest"] + ([] if v.get("identified", True) else v.get("alternatives", []))
    errs, effect_ok, target_ok = [], [], []
    for t in truth:
        match = [f for f in named if f["effect"] == t["effect"]]
        effect_ok.append(bool(match))
        hit = [f for f in match if f["target"] == t["target"]]
        target_ok.append(bool(hit))
        if hit:
            errs.append(abs(hit[0]["value"] - t["value"]) / abs(t["value"]))
    if len(truth) == 1:
        first = named[:1] if v.get("identified", True) else named
        row["effect_first"] = any(f["effect"] == truth[0]["effect"] for f in first)
        row["target_ok"] = any(f["effect"] == truth[0]["effect"] and f["target"] == truth[0]["target"]
                               for f in first)
        row["extra_effects"] = max(len(named) - 1, 0)
    else:
        row["effect_first"] = all(effect_ok)
        row["target_ok"] = all(target_ok)
    row["mag_err"] = max(errs) if len(errs) == len(truth) else None
    row["pass"] = (v["explained"] and row["effect_first"] and row["target_ok"]
                   and row["mag_err"] is not None and row["mag_err"] <= 0.25
                   and row["shrink"] >= 0.7)
    return row


def fmt_effects(es):
    return " + ".join(f"{e['effect']}:{e['target']}={e['value']:.4g}" for e in es) or "—"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cases", type=int, default=len(PLAN), help="generator A cases")
    ap.add_argument("--episodes", type=int, default=20, help="generator A episodes")
    ap.add_argument("--steps", type=int, default=150, help="generator A frames")
    ap.add_argument("--episodes-b", type=int, default=24, help="generator B episodes")
    ap.add_argument("--generators", default="a,b", help="which generators to score (a, b)")
    ap.add_argument("--bin", default="target/debug/closedloop")
    ap.add_argument("--work", default="/tmp/gap-bench")
    ap.add_argument("--out", default=None, help="write results.json and report.md here")
    ap.add_argument("--keep-reports", type=int, default=2,
                    help="copy this many case report folders into --out as examples")
    a = ap.parse_args()
    gens = a.generators.split(",")
    os.makedirs(a.work, exist_ok=True)
    jobs = []  # (generator, scene, kind, maker)
    if "a" in gens:
        sizes = {}
        for scene in ("arm", "push"):
            nominal = os.path.join(a.work, f"sizes_{scene}")
            make(scene, nominal, [], 10_000 + a.seed, a)
            sizes[scene] = command_sizes(nominal)
        for i in range(a.cases):
            scene, kind = PLAN[i % len(PLAN)]
            jobs.append(("A", i, scene, kind, sizes,
                         lambda sc, out, t, sd, _o=None: make(sc, out, t, sd, a)))
    if "b" in gens:
        sizes_b = {}
        for scene, opts in (("arm", ARM_B), ("push", PUSH_B), ("pendubot", PEND_B)):
            nominal = os.path.join(a.work, f"sizes_b_{scene}")
            make_b(scene, nominal, [], 20_000 + a.seed, opts, a)
            sizes_b[scene] = command_sizes(nominal)
        for i, (scene, kind, opts) in enumerate(PLAN_B):
            jobs.append(("B", i, scene, kind, sizes_b,
                         lambda sc, out, t, sd, _o=opts: make_b(sc, out, t, sd, _o, a)))
    rows = []
    for gen, i, scene, kind, sizes, maker in jobs:
        rng = np.random.default_rng([a.seed, i] if gen == "A" else [a.seed, 7, i])
        truth = draw(rng, scene, kind, sizes)
        tag = f"{gen.lower()}{i:02d}"
        data = os.path.join(a.work, f"case{tag}")
        report = os.path.join(a.work, f"case{tag}_report")
        subprocess.run(["rm", "-rf", data])
        maker(scene, data, truth, 1000 * a.seed + i + (0 if gen == "A" else 500))
        t0 = time.time()
        run([a.bin, "--quiet", "gap", "diagnose", "--scene", SCENES[scene]["path"], "--real", data,
             "--out", report, "--overwrite"])
        wall = time.time() - t0
        with open(os.path.join(report, "report.json")) as f:
            rep = json.load(f)
        row = score(truth, kind, rep)
        row.update(generator=gen, case=i, scene=scene, kind=kind, truth=truth, wall_s=wall,
                   report=report)
        rows.append(row)
        print(f"{gen} case {i:2d} {scene:8s} {kind:20s} truth {fmt_effects(truth):45s} -> "
              f"{fmt_effects(row['found']) if row['found'] else 'unexplained/no gap'} "
              f"[{'PASS' if row['pass'] else 'fail'}] {wall:.1f} s", flush=True)
    per = {g: summarize([r for r in rows if r["generator"] == g]) for g in sorted({r["generator"] for r in rows})}
    summary = {"overall": summarize(rows), "per_generator": per}
    print(json.dumps(summary, indent=1))
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "results.json"), "w") as f:
            json.dump({"args": vars(a), "summary": summary, "cases": rows}, f, indent=1)
        with open(os.path.join(a.out, "report.md"), "w") as f:
            f.write(markdown(rows, summary, a))
        keep = [r for r in rows if r["kind"] in ("pair",) or r["kind"] in OUT_OF_LIBRARY][: a.keep_reports]
        for r in keep:
            dst = os.path.join(a.out, f"example_{r['generator'].lower()}{r['case']:02d}_{r['kind']}")
            subprocess.run(["rm", "-rf", dst])
            subprocess.run(["cp", "-r", r["report"], dst], check=True)


def summarize(rows):
    lib = [r for r in rows if r["kind"] not in OUT_OF_LIBRARY | {"none"}]
    single = [r for r in lib if r["kind"] != "pair"]
    pairs = [r for r in lib if r["kind"] == "pair"]
    out_lib = [r for r in rows if r["kind"] in OUT_OF_LIBRARY]
    none = [r for r in rows if r["kind"] == "none"]
    frac = lambda xs, k: (sum(bool(r.get(k)) for r in xs) / len(xs)) if xs else None  # noqa: E731
    errs = [r["mag_err"] for r in lib if r.get("mag_err") is not None]
    return {
        "cases": len(rows),
        "in_library": len(lib),
        "effect_first": frac(single, "effect_first"),
        "target_right": frac(single, "target_ok"),
        "magnitude_within_25pct": (sum(e <= 0.25 for e in errs) / len(lib)) if lib else None,
        "median_magnitude_error": float(np.median(errs)) if errs else None,
        "median_heldout_shrink": float(np.median([r["shrink"] for r in lib])) if lib else None,
        "shrink_at_least_70pct": frac([{"x": r["shrink"] >= 0.7} for r in lib], "x"),
        "pairs_both_found": frac(pairs, "effect_first") if pairs else None,
        "pairs_targets_right": frac(pairs, "target_ok") if pairs else None,
        "out_of_library_unexplained": frac([{"x": not r["explained"]} for r in out_lib], "x"),
        "out_of_library_top_dim_right": frac(out_lib, "top_dim_ok"),
        "out_of_library_top_joint_right": frac(out_lib, "top_joint_ok"),
        "in_library_explained": frac(lib, "explained"),
        "in_library_named": frac([{"x": r.get("effect_first") and r.get("target_ok") and r["explained"]}
                                  for r in lib], "x"),
        "nominal_no_gap": frac(none, "pass"),
        "passed": sum(r["pass"] for r in rows),
        "max_elapsed_s": max(r["elapsed_s"] for r in rows),
        "median_elapsed_s": float(np.median([r["elapsed_s"] for r in rows])),
    }


def score_table(s):
    pct = lambda x: "—" if x is None else f"{100 * x:.0f}%"  # noqa: E731
    return [
        "| score | value | target |", "|---|---|---|",
        f"| in-library: verdict names the effect (explained, right effect and target) | {pct(s['in_library_named'])} | ≥ 90% |",
        f"| in-library: right effect first or among tied alternatives (singles) | {pct(s['effect_first'])} | |",
        f"| right target (singles) | {pct(s['target_right'])} | right |",
        f"| magnitude within 25% (all in-library) | {pct(s['magnitude_within_25pct'])} | ≥ 90% |",
        f"| median magnitude error | {pct(s['median_magnitude_error'])} | |",
        f"| held-out shrink ≥ 70% | {pct(s['shrink_at_least_70pct'])} (median {pct(s['median_heldout_shrink'])}) | ≥ 70% |",
        f"| pairs: both effects found / targets right | {pct(s['pairs_both_found'])} / {pct(s['pairs_targets_right'])} | both |",
        f"| in-library cases explained (bootstrap test stands) | {pct(s['in_library_explained'])} | |",
        f"| out of library: unexplained | {pct(s['out_of_library_unexplained'])} | 100% |",
        f"| out of library: top joint by missing force / top observed dimension | {pct(s['out_of_library_top_joint_right'])} / {pct(s['out_of_library_top_dim_right'])} | either |",
        f"| nominal data: no gap | {pct(s['nominal_no_gap'])} | 100% |",
        f"| diagnosis time, median / max | {s['median_elapsed_s']:.1f} s / {s['max_elapsed_s']:.1f} s | ≤ 60 s |",
        f"| cases passed | {s['passed']} / {s['cases']} | |",
        "",
    ]


def markdown(rows, summary, a):
    lines = [
        "# Sim-to-real gap benchmark: scores\n",
        f"Command: `.venv/bin/python bench/gap/run_bench.py --seed {a.seed} --cases {a.cases} "
        f"--episodes {a.episodes} --steps {a.steps} --episodes-b {a.episodes_b} "
        f"--generators {a.generators} --out {a.out}` "
        f"(diagnosis binary `{a.bin}`, on this 2-core machine).\n",
        "## Overall\n",
    ] + score_table(summary["overall"])
    for g, s in summary["per_generator"].items():
        lines += [f"## Generator {g}\n"] + score_table(s)
        lines += [
            "| # | scene | kind | hidden truth | verdict | p (corrected) | mag. err | held-out shrink | time | pass |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in [r for r in rows if r["generator"] == g]:
            verdict = fmt_effects(r["found"]) if r["found"] else (
                "no gap" if r["explained"] else
                f"unexplained (closest {fmt_effects(r['closest'])}; top dim {r['top_dim']}, top joint {r['top_joint']})")
            if r.get("alternatives") and not r.get("identified", True):
                verdict += f" — or {fmt_effects(r['alternatives'])}"
            me = r.get("mag_err")
            p = r.get("p_corrected")
            lines.append(
                f"| {r['case']} | {r['scene']} | {r['kind']} | {fmt_effects(r['truth'])} | {verdict} | "
                f"{'—' if p is None else f'{p:.3f}'} | "
                f"{'—' if me is None else f'{100 * me:.1f}%'} | {100 * r['shrink']:.1f}% | "
                f"{r['elapsed_s']:.1f} s | {'✓' if r['pass'] else '✗'} |")
        lines.append("")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
