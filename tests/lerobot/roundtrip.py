"""Round trips between closedloop and the real LeRobot package (0.4.4), driven by
tests/cli_lerobot.rs with LeRobot's own venv (scripts/setup.sh installs it outside the
clone, see README). Each subcommand exits non-zero with the reason on failure.

  edit ROOT WORK        LeRobotDataset reads our image dataset at ROOT; LeRobot's
                        split_dataset and delete_episodes write WORK/split_train,
                        WORK/split_val and WORK/deleted, whose stats.json must keep every
                        feature (image quantiles included)
  train ROOT OUT MODE   lerobot-train --steps 2 (ACT, CPU) on ROOT with MODE (MEAN_STD or
                        QUANTILES) for every feature type
  video SRC OUT         LeRobot writes OUT, a video dataset (AV1, its default) with SRC's
                        state and action (our pendubot fixture) and a camera
"""
import os
import subprocess
import sys
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("HF_DATASETS_OFFLINE", "1")

import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset

QUANTILES = ["q01", "q10", "q50", "q90", "q99"]


def fail(msg):
    print(msg, file=sys.stderr)
    sys.exit(1)


def check_stats(ds, where):
    stats = ds.meta.stats
    for key, f in ds.meta.features.items():
        if f["dtype"] in ("string",) or key in ("index", "episode_index", "frame_index", "task_index", "timestamp"):
            continue
        if key not in stats:
            fail(f"{where}: stats.json lost '{key}'")
        for q in QUANTILES + ["mean", "std", "min", "max"]:
            if q not in stats[key]:
                fail(f"{where}: stats.json '{key}' has no {q}")


def edit(root, work):
    work = Path(work)
    ds = LeRobotDataset("local/ours", root=root)
    n = ds.meta.total_episodes
    if n < 4:
        fail(f"need 4 episodes, {root} has {n}")
    item = ds[0]
    cams = ds.meta.camera_keys
    if not cams:
        fail("LeRobot sees no camera in our dataset")
    if tuple(item[cams[0]].shape)[0] != 3:
        fail(f"image tensor shape {tuple(item[cams[0]].shape)}")
    check_stats(ds, "ours")
    from lerobot.datasets.dataset_tools import delete_episodes, split_dataset

    parts = split_dataset(ds, {"train": list(range(n - 1)), "val": [n - 1]}, output_dir=work / "split")
    for name, part in parts.items():
        check_stats(part, f"split {name}")
    deleted = delete_episodes(ds, [0], output_dir=work / "deleted", repo_id="local/deleted")
    check_stats(deleted, "deleted")
    if deleted.meta.total_episodes != n - 1:
        fail(f"delete_episodes left {deleted.meta.total_episodes} episodes")
    print(f"edited: split train {parts['train'].meta.total_episodes} val {parts['val'].meta.total_episodes}, "
          f"deleted -> {deleted.meta.total_episodes}")
    for name, part in parts.items():
        print(f"split_{name}={part.root}")


def train(root, out, mode):
    lerobot_train = Path(sys.executable).parent / "lerobot-train"
    mapping = '{"VISUAL": "%s", "STATE": "%s", "ACTION": "%s"}' % (mode, mode, mode)
    cmd = [
        str(lerobot_train),
        "--dataset.repo_id=local/ours",
        f"--dataset.root={root}",
        "--policy.type=act",
        "--policy.device=cpu",
        "--policy.push_to_hub=false",
        "--policy.pretrained_backbone_weights=null",
        "--policy.dim_model=64",
        "--policy.n_heads=2",
        "--policy.dim_feedforward=64",
        "--policy.chunk_size=4",
        "--policy.n_action_steps=4",
        f"--policy.normalization_mapping={mapping}",
        "--steps=2",
        "--batch_size=2",
        "--num_workers=0",
        "--save_checkpoint=false",
        "--eval_freq=0",
        "--log_freq=1",
        "--wandb.enable=false",
        f"--output_dir={out}",
    ]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"lerobot-train ({mode}) failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    log = r.stdout + r.stderr
    if "step:2 " not in log or "End of training" not in log:
        fail(f"lerobot-train ({mode}) did not log its 2 steps:\n{log[-3000:]}")
    loss = [l.split("loss:")[1].split()[0] for l in log.splitlines() if "step:2 " in l and "loss:" in l]
    print(f"lerobot-train {mode}: ok (loss at step 2: {loss[0] if loss else '?'})")


def video(src, out):
    ours = LeRobotDataset("local/pendubot", root=src)
    f = ours.meta.features
    features = {
        "observation.state": {"dtype": "float32", "shape": tuple(f["observation.state"]["shape"]),
                              "names": f["observation.state"]["names"]},
        "action": {"dtype": "float32", "shape": tuple(f["action"]["shape"]), "names": f["action"]["names"]},
        "observation.images.top": {"dtype": "video", "shape": (64, 64, 3),
                                   "names": ["height", "width", "channels"]},
    }
    ds = LeRobotDataset.create(repo_id="local/pendubot_video", fps=ours.meta.fps, features=features,
                               root=out, robot_type=ours.meta.robot_type, use_videos=True)
    hf = ours.hf_dataset.with_format(None)
    tasks = ours.meta.tasks
    task_names = {int(i): t for t, i in zip(tasks.index, tasks["task_index"])}
    y, x = np.mgrid[0:64, 0:64]
    for ep in range(ours.meta.total_episodes):
        e = ours.meta.episodes[ep]
        for row in range(e["dataset_from_index"], e["dataset_to_index"]):
            r = hf[row]
            s = np.asarray(r["observation.state"], dtype=np.float32).reshape(features["observation.state"]["shape"])
            img = np.stack([4 * x, 4 * y, np.full_like(x, int(128 + 100 * np.tanh(s[0])))], -1).astype(np.uint8)
            act = np.asarray(r["action"], dtype=np.float32).reshape(features["action"]["shape"])
            ds.add_frame({"observation.state": s, "action": act,
                          "observation.images.top": img, "task": task_names[int(r["task_index"])]})
        ds.save_episode()
    ds.finalize()
    print(f"video dataset: {ds.meta.total_episodes} episodes, {ds.meta.total_frames} frames")


if __name__ == "__main__":
    cmd, *args = sys.argv[1:]
    {"edit": edit, "train": train, "video": video}[cmd](*args)
