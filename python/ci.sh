#!/usr/bin/env bash
# CI's Python phase (issue 27): a fresh virtual environment (target/py-venv) with the pinned
# packages of python/requirements-ci.txt, the wheel built and installed with `pip install
# ./python` (maturin, the workspace's `wheel` profile, into target/wheel), then pytest. XTASK
# names the xtask binary the tests compare with (the test-profile build of `.ci/run`).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
target="${CARGO_TARGET_DIR:-$root/target}"
venv="$target/py-venv"
python="${PYTHON:-$(command -v python3.11 || command -v python3)}"
rm -rf "$venv"
"$python" -m venv "$venv"
export PATH="$venv/bin:$PATH"
pip() { "$venv/bin/python" -m pip --disable-pip-version-check --no-input "$@"; }
pip install --quiet -r "$root/python/requirements-ci.txt"
t0=$(date +%s)
# No build isolation: the pinned maturin of the venv builds the wheel.
pip install --quiet --no-build-isolation "$root/python"
echo "wheel built and installed in $(( $(date +%s) - t0 )) s"
cd "$root"
XTASK="${XTASK:-$target/debug/xtask}" "$venv/bin/python" -m pytest python/tests -q -p no:cacheprovider
