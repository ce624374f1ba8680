#!/usr/bin/env bash
# Idempotent set-up of everything closedloop needs on a fresh Debian machine:
#   - Mesa's EGL (software offscreen rendering) from Debian,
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

# 1. Debian packages (EGL + Mesa drivers; python venv support; DejaVu for plot text).
need_pkgs=()
for p in libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 python3-venv fonts-dejavu-core; do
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
