#!/usr/bin/env bash
# Creates the virtual environment of the simulator checks, target/sim-venv, with the pinned
# packages of sim/requirements.txt, and prints its python on stdout. The install is skipped when
# the venv was built from exactly these requirements: a stamp file with their hash is written
# last, so an interrupted install has no stamp and is redone from scratch.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/target/sim-venv"
req="$root/sim/requirements.txt"
stamp="$venv/.requirements.sha256"
want="$(sha256sum "$req" | cut -d' ' -f1)"
# mujoco and pin ship wheels for this Python; PYTHON overrides the choice.
python="${PYTHON:-$(command -v python3.11 || command -v python3)}"
if [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  echo "sim venv up to date: $venv" >&2
else
  echo "creating sim venv: $venv ($("$python" --version 2>&1))" >&2
  rm -rf "$venv"
  "$python" -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --no-input -r "$req" >&2
  echo "$want" > "$stamp.tmp" && mv "$stamp.tmp" "$stamp"
fi
echo "$venv/bin/python"
