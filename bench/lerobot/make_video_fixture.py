"""Writes datasets/fixtures/lerobot_video_av1 with the real LeRobot package (0.4.4): a
video dataset (LeRobot's default AV1 camera encoding) that closedloop's reader is tested
against without LeRobot being installed.

Three episodes of 20 frames at 10 fps; the 64x64 camera `observation.images.top` shows a
gradient background and a white 11x11 square whose centre is `observation.state` (pixel
coordinates scaled to [-1, 1]); `action` is the next state minus this one. The pattern is
the one `tests/cli_lerobot_video.rs` recomputes to check the decoded pixels.

Run with LeRobot's venv (scripts/setup.sh makes it):
    ~/.cache/closedloop/lerobot-0.4.4/bin/python bench/lerobot/make_video_fixture.py OUT
"""
import os
import shutil
import sys

os.environ.setdefault("HF_HUB_OFFLINE", "1")
import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset

W = H = 64
EPISODES, FRAMES, FPS = 3, 20, 10


def centre(ep, k):
    return 12 + (k * 2 + ep * 5) % 40, 12 + (k * 3 + ep * 7) % 40


def image(ep, k):
    y, x = np.mgrid[0:H, 0:W]
    img = np.stack([4 * x, 4 * y, np.full_like(x, 40 + 10 * ep)], axis=-1).astype(np.uint8)
    cx, cy = centre(ep, k)
    img[(abs(x - cx) <= 5) & (abs(y - cy) <= 5)] = 255
    return img


def state(ep, k):
    cx, cy = centre(ep, k)
    return np.array([cx / (W - 1) * 2 - 1, cy / (H - 1) * 2 - 1], dtype=np.float32)


def main(out):
    if os.path.exists(out):
        shutil.rmtree(out)
    features = {
        "observation.state": {"dtype": "float32", "shape": (2,), "names": ["x", "y"]},
        "action": {"dtype": "float32", "shape": (2,), "names": ["dx", "dy"]},
        "observation.images.top": {
            "dtype": "video",
            "shape": (H, W, 3),
            "names": ["height", "width", "channels"],
        },
    }
    ds = LeRobotDataset.create(
        repo_id="closedloop/lerobot_video_av1",
        fps=FPS,
        features=features,
        root=out,
        robot_type="synthetic_square",
        use_videos=True,
    )
    for ep in range(EPISODES):
        for k in range(FRAMES):
            ds.add_frame(
                {
                    "observation.state": state(ep, k),
                    "action": state(ep, k + 1) - state(ep, k),
                    "observation.images.top": image(ep, k),
                    "task": "follow the square",
                }
            )
        ds.save_episode()
    ds.finalize()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "datasets/fixtures/lerobot_video_av1")
