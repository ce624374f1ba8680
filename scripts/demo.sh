#!/usr/bin/env bash
# Sets up what is missing, then runs the main job on a small default (about 4 minutes on 2
# cores after the build):
#   1. trains a reacher policy with TRPO (500 iterations: the quickest method here that
#      brings the fingertip within the 2 cm target radius), with its learning curve;
#   2. evaluates it without exploration noise on 100 fresh starts;
#   3. exports its checkpoint with PyTorch names and an architecture block;
#   4. renders a GIF of the learned behaviour;
#   5. records a small LeRobot camera dataset of the scripted controller and validates it;
#   6. diagnoses the sim-to-real gap of a bundled pendubot dataset whose effect the tool is
#      not told (datasets/fixtures/gap_pendubot_withheld; the truth is printed after).
# Everything goes to out/demo/ (replaced on every run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build -p closedloop-cli --quiet
bin=target/debug/closedloop
out=out/demo
run=$out/checkpoints/trpo-reacher
rm -rf "$out"
mkdir -p "$out"
start=$(date +%s)
step() { echo; echo "== $* ($(($(date +%s) - start)) s)"; }

step "1/6 training a reacher policy: TRPO, 500 iterations"
"$bin" train trpo --task reacher_v1 --iterations 500 --checkpoints "$out/checkpoints" --run trpo-reacher
cp "$run/training.png" "$out/learning_curve.png"

step "2/6 evaluating it on 100 fresh starts (no exploration noise)"
"$bin" eval --checkpoint "$run/final" --episodes 100 --json "$out/eval.json"

step "3/6 exporting the policy (PyTorch names, architecture in config.json)"
"$bin" checkpoint export --from "$run/final" --policy-only --out "$out/policy_export"

step "4/6 a GIF of the learned behaviour"
"$bin" render --scene reacher_v1 --camera top --size 256x256 --frames 150 --checkpoint "$run/final" --out "$out/reacher_trpo.gif"

step "5/6 a LeRobot camera dataset of the scripted controller"
"$bin" dataset record --scene reacher_v1 --episodes 5 --camera top --size 64x64 --out "$out/reacher_scripted"
"$bin" dataset validate "$out/reacher_scripted"

step "6/6 gap diagnosis of a withheld-effect pendubot dataset"
"$bin" gap diagnose --scene gap_pendubot_v1 --real datasets/fixtures/gap_pendubot_withheld --out "$out/gap_report"
echo "the effect injected into that dataset (not shown to the tool): $(cat datasets/fixtures/gap_pendubot_withheld.truth.json)"

step "done"
cat <<MSG
outputs:
  policy checkpoint     $run/final
  learning curve        $out/learning_curve.png
  evaluation            $out/eval.json
  exported policy       $out/policy_export
  learned behaviour     $out/reacher_trpo.gif
  camera dataset        $out/reacher_scripted
  gap report            $out/gap_report/report.md
MSG
