#!/usr/bin/env bash
# Sets up what is missing, then runs the main job on a small default: renders a camera frame
# of reacher_v1, records a 5-episode dataset of its scripted controller (with camera images)
# and prints the dataset's summary. Outputs go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release -p closedloop-cli --quiet
bin=target/release/closedloop
mkdir -p out/demo
"$bin" render --scene reacher_v1 --camera top --size 256x256 --out out/demo/reacher_top.png
"$bin" render --scene gripper_pusher_v1 --camera top --size 320x240 --frames 60 --out out/demo/gripper_pusher.gif
"$bin" dataset record --scene reacher_v1 --episodes 5 --camera top --size 64x64 --overwrite --out out/demo/reacher_scripted
"$bin" dataset validate out/demo/reacher_scripted
