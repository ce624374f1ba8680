#!/usr/bin/env python3
"""Which pose errors make a random grasp fail? Reads a grasp set of `closedloop tactile
collect` (LeRobot v3 parquet) and prints, per object, the success rate in each quartile
of every |pose error| dimension (error = pose - nominal top grasp; x, y in the world
frame and in the hand's yawed frame) and its correlation with success.

    .venv/bin/python scripts/tactile_failure_causes.py DATASET

Needs numpy and pyarrow (the project's .venv from scripts/setup.sh has both).
"""
import glob
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

BOWL_X = {0: 0.0, 1: 0.45, 2: 0.90, 3: 1.35}  # GraspObject::bowl_x, scene order
NAMES = {0: "cylinder", 1: "box", 2: "ball", 3: "novel"}


def column(table, name):
    return np.array(table[name].combine_chunks().to_pylist(), dtype=float)


def main(root):
    files = sorted(glob.glob(f"{root}/data/*/*.parquet"))
    if not files:
        sys.exit(f"no parquet files under {root}/data")
    t = pa.concat_tables([pq.read_table(f, columns=["episode_index", "frame_index", "grasp.pose", "grasp.held", "grasp.object"]) for f in files])
    first = column(t, "frame_index").ravel() == 0
    pose = column(t, "grasp.pose")[first]
    held = column(t, "grasp.held").ravel()[first]
    obj = column(t, "grasp.object").ravel()[first].astype(int)
    for o in sorted(set(obj)):
        m = obj == o
        p, h = pose[m].copy(), held[m]
        p[:, 0] -= BOWL_X[o]
        p[:, 2] -= np.median(p[:, 2])
        yaw = p[:, 5]
        # The object's offset from the hand, in the hand's yawed frame.
        hx = -(np.cos(yaw) * p[:, 0] + np.sin(yaw) * p[:, 1])
        hy = -(-np.sin(yaw) * p[:, 0] + np.cos(yaw) * p[:, 1])
        dims = {
            "|x|": abs(p[:, 0]), "|y|": abs(p[:, 1]), "|x hand|": abs(hx), "|y hand|": abs(hy),
            "z": p[:, 2], "|roll|": abs(p[:, 3]), "|pitch|": abs(p[:, 4]), "|yaw|": abs(yaw),
        }
        print(f"{NAMES.get(o, o)}: {int(h.sum())} of {len(h)} held; success per quartile (low → high), correlation")
        for k, v in dims.items():
            q = np.quantile(v, [0.25, 0.5, 0.75])
            b = np.digitize(v, q)
            rates = " ".join(f"{h[b == i].mean():.2f}" for i in range(4))
            print(f"  {k:9s} {rates}   r = {np.corrcoef(v, h)[0, 1]:+.2f}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
