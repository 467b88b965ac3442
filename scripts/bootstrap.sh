#!/usr/bin/env bash
# Install what hairvtk needs on a fresh Debian 12 machine, into ./.venv.
#   scripts/bootstrap.sh          the package (off-screen rendering through Mesa's EGL)
#   scripts/bootstrap.sh test     plus the test tools, Xvfb for the window tests and, in
#                                 .venv-blender, the bpy wheel (a real Blender for the tests
#                                 and .blend exports: bpy pins numpy < 2; tests/conftest.py
#                                 finds it there, or through HAIRVTK_BPY_PYTHON)
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-}"

# libllvm19: Dr.Jit's LLVM backend for Mitsuba's llvm_ad_rgb variant (Debian 12's default LLVM 15 crashes it)
packages="libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libglx-mesa0 libx11-6 libxrender1 libllvm19"
if [ "$extras" = test ]; then packages="$packages xvfb xauth xdotool chromium chromium-driver"; fi
python3 -c "import ensurepip, venv" 2>/dev/null || packages="$packages python3-venv"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "installing system packages:$missing" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --disable-pip-version-check --upgrade pip
if [ -n "$extras" ]; then
  PYTHONWARNINGS=ignore .venv/bin/python -m pip install -q --disable-pip-version-check -e ".[$extras]"
else
  PYTHONWARNINGS=ignore .venv/bin/python -m pip install -q --disable-pip-version-check -e .
fi

# The tests that import our files into a real Blender (tests/test_usd_blender.py) run the bpy
# wheel (Blender 5.0.1 as a Python module, Python 3.11 only) in a venv of its own: it pins
# numpy < 2, and hairvtk's venv has numpy 2.
if [ "$extras" = test ]; then
  python3 -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || {
    echo "bootstrap: the bpy wheel 5.0.1 needs Python 3.11 (python3 is $(python3 -V))" >&2; exit 2; }
  [ -x .venv-blender/bin/python ] || python3 -m venv .venv-blender
  .venv-blender/bin/python -m pip install -q --disable-pip-version-check "bpy==5.0.1"
fi
