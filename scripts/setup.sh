#!/usr/bin/env bash
# Idempotent set-up of everything closedloop needs on a fresh Debian machine:
#   - Mesa's EGL (software offscreen rendering) and FFmpeg's libraries from Debian,
#   - libmujoco.so.3.17.0 unpacked from PyPI's mujoco==3.17.0 wheel into vendor/mujoco,
#   - the Python reference packages used by tests and benchmarks (mujoco, pyarrow, numpy),
#     in a project venv at .venv.
# Quiet when everything is already in place. Set CLOSEDLOOP_SETUP_VERBOSE=1 to see each step.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
MUJOCO_VERSION=3.17.0
vendor="$root/vendor/mujoco"
say() { [ "${CLOSEDLOOP_SETUP_VERBOSE:-0}" = 1 ] && echo "setup: $*" >&2 || true; }
note() { echo "setup: $*" >&2; }

# 1. Debian packages (EGL + Mesa drivers; python venv support; DejaVu for plot text;
#    FFmpeg's libraries, pkg-config and libclang for the video features of datasets).
need_pkgs=()
for p in libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 python3-venv fonts-dejavu-core \
         libavcodec-dev libavformat-dev libavutil-dev libswscale-dev pkg-config libclang-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need_pkgs+=("$p")
done
if [ ${#need_pkgs[@]} -gt 0 ]; then
  note "installing Debian packages: ${need_pkgs[*]}"
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need_pkgs[@]}" >/dev/null
fi

# 2. Python: a project venv with the reference packages.
py="${PYTHON:-python3}"
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
  say "creating $venv"
  "$py" -m venv "$venv" 2>/dev/null || { note "python3 -m venv failed; install python3-venv"; exit 1; }
fi
if ! "$venv/bin/python" -c "import mujoco, pyarrow, numpy, safetensors; assert mujoco.__version__ == '$MUJOCO_VERSION'" 2>/dev/null; then
  note "installing Python reference packages (mujoco==$MUJOCO_VERSION, pyarrow, numpy, safetensors) into .venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "mujoco==$MUJOCO_VERSION" pyarrow numpy safetensors >/dev/null
fi

# 3. libmujoco from the wheel (the wheel in the venv is the same file pip download would fetch).
if [ ! -e "$vendor/libmujoco.so.$MUJOCO_VERSION" ]; then
  note "unpacking libmujoco.so.$MUJOCO_VERSION into vendor/mujoco"
  tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
  "$venv/bin/python" -m pip download -q --disable-pip-version-check --no-deps "mujoco==$MUJOCO_VERSION" -d "$tmp" >/dev/null
  whl="$(ls "$tmp"/mujoco-"$MUJOCO_VERSION"-*.whl | head -1)"
  mkdir -p "$vendor"
  "$venv/bin/python" - "$whl" "$vendor" "$MUJOCO_VERSION" <<'PY'
import sys, zipfile, os
whl, out, ver = sys.argv[1:]
name = f"libmujoco.so.{ver}"
with zipfile.ZipFile(whl) as z:
    member = next(m for m in z.namelist() if m.endswith("/" + name))
    tmp = os.path.join(out, name + ".part")
    with z.open(member) as src, open(tmp, "wb") as dst:
        dst.write(src.read())
    os.rename(tmp, os.path.join(out, name))
PY
fi
ln -sfn "libmujoco.so.$MUJOCO_VERSION" "$vendor/libmujoco.so"
say "ready: $vendor"

# 4. LeRobot 0.4.4 (with PyTorch, ~6 GB, of which ~3 GB CUDA libraries PyPI's torch wheel
#    pulls even for CPU use) for the interoperability tests (tests/cli_lerobot.rs), in a
#    venv outside the clone so a machine installs it once: $CLOSEDLOOP_LEROBOT_VENV, by
#    default ~/.cache/closedloop/lerobot-0.4.4. LeRobot needs Python >= 3.10 (this
#    machine's python3 is 3.11). CLOSEDLOOP_SKIP_LEROBOT=1 leaves it out (those tests then
#    fail and say so).
LEROBOT_VERSION=0.4.4
lerobot_venv="${CLOSEDLOOP_LEROBOT_VENV:-$HOME/.cache/closedloop/lerobot-$LEROBOT_VERSION}"
if [ "${CLOSEDLOOP_SKIP_LEROBOT:-0}" != 1 ] && ! "$lerobot_venv/bin/python" -c \
    "import importlib.metadata as m, torch; assert m.version('lerobot') == '$LEROBOT_VERSION'" 2>/dev/null; then
  note "installing lerobot==$LEROBOT_VERSION with PyTorch into $lerobot_venv (once per machine; ~6 GB)"
  mkdir -p "$(dirname "$lerobot_venv")"
  [ -x "$lerobot_venv/bin/python" ] || "$py" -m venv "$lerobot_venv"
  "$lerobot_venv/bin/python" -m pip install -q --disable-pip-version-check "lerobot==$LEROBOT_VERSION" >/dev/null
fi
