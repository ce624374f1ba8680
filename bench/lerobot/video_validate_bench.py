"""Times `closedloop dataset validate` on a LeRobot video dataset against decoding the
same frames with PyAV (the decoder LeRobot's own `pyav` backend uses), best of N runs.

    ~/.cache/closedloop/lerobot-0.4.4/bin/python bench/lerobot/video_validate_bench.py \
        IMAGE_DATASET WORK_DIR [closedloop binary] [runs]

IMAGE_DATASET is converted to a video dataset with LeRobot's own
`convert_image_to_video_dataset` (AV1, its defaults) into WORK_DIR/video.
"""
import glob
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
import av
from lerobot.datasets.dataset_tools import convert_image_to_video_dataset
from lerobot.datasets.lerobot_dataset import LeRobotDataset


def best(f, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main(src, work, binary="target/debug/closedloop", runs=7):
    runs = int(runs)
    out = os.path.join(work, "video")
    if os.path.exists(out):
        shutil.rmtree(out)
    convert_image_to_video_dataset(LeRobotDataset("local/src", root=src), output_dir=Path(out), num_workers=2)
    files = sorted(glob.glob(os.path.join(out, "videos", "*", "*", "*.mp4")))
    frames = [0]

    def pyav():
        n = 0
        for f in files:
            with av.open(f) as c:
                for fr in c.decode(video=0):
                    fr.to_ndarray(format="rgb24")
                    n += 1
        frames[0] = n

    t_av = best(pyav, runs)
    t_start = best(lambda: subprocess.run([binary, "--version"], check=True, capture_output=True), runs)
    t_val = best(lambda: subprocess.run([binary, "dataset", "validate", out], check=True, capture_output=True), runs)
    size = sum(os.path.getsize(f) for f in files)
    print(f"{len(files)} video file(s), {size / 1e6:.2f} MB, {frames[0]} frames")
    print(f"closedloop dataset validate (minus the binary's {t_start * 1e3:.0f} ms start): {t_val - t_start:.3f} s")
    print(f"PyAV decode of every frame to RGB: {t_av:.3f} s")
    print(f"ratio: {(t_val - t_start) / t_av:.2f}x")


if __name__ == "__main__":
    main(*sys.argv[1:])
