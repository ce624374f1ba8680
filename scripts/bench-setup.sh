#!/usr/bin/env bash
# Optional: a separate venv (.venv-bench) with PyTorch (CPU use of PyPI's wheel) and the
# project's reference packages, for the PyTorch comparisons of `closedloop bench nets|ppo`
# and scikit-learn for `closedloop bench tactile`.
# Not needed by the tests or CI (PyPI's torch wheel pulls ~3 GB of CUDA libraries).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
venv=.venv-bench
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
if ! "$venv/bin/python" -c "import torch, numpy, mujoco, sklearn" 2>/dev/null; then
  echo "installing torch, numpy, scikit-learn, mujoco==3.17.0 into $venv (large download)" >&2
  "$venv/bin/python" -m pip install -q --disable-pip-version-check torch numpy scikit-learn "mujoco==3.17.0"
fi
echo "$venv/bin/python"
