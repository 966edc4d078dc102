#!/usr/bin/env bash
# The simulator checks (issue 14): every exported model loaded and checked inside MuJoCo, and the
# Korayem URDF in Pinocchio, against our kinematics and dynamics. Called by .ci/run.
#   sim/run.sh            all models
#   sim/run.sh MODEL...   some of lenarcic, suh, korayem
# Installs the pinned simulators into target/sim-venv on first use (sim/setup.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
start=$(date +%s)
python="$(bash sim/setup.sh)"
out="$root/target/sim"
mkdir -p "$out"
# XTASK names an xtask binary already built (.ci/run passes the one `cargo test --workspace`
# built); without it, the test-profile build.
if [ -n "${XTASK:-}" ]; then
  xtask="$XTASK"
else
  cargo build --quiet --profile test -p xtask
  xtask="${CARGO_TARGET_DIR:-$root/target}/debug/xtask"
fi
models=("$@")
[ ${#models[@]} -gt 0 ] || models=(lenarcic suh korayem)
passed=0 failed=0
# Each case is MODEL or MODEL:DESIGN_FILE; the paper's Lenarčič design is also run as a user's
# design file (docs/designs/), to check the --design path.
cases=()
for model in "${models[@]}"; do
  cases+=("$model")
  [ "$model" = lenarcic ] && cases+=("lenarcic:docs/designs/parallel-shoulder-wide-platform.toml")
done
for case in "${cases[@]}"; do
  model="${case%%:*}"
  design=()
  name="$model"
  if [ "$case" != "$model" ]; then
    design=(--design "${case#*:}")
    name="$model-$(basename "${case#*:}" .toml)"
  fi
  "$xtask" mjcf "$model" "${design[@]}" --poses 100 --out "$out/$name.xml" --reference "$out/$name.json"
  case "$model" in
    korayem)
      "$xtask" urdf korayem > "$out/korayem.urdf.tmp" && mv "$out/korayem.urdf.tmp" "$out/korayem.urdf"
      cmd=("$python" "$root/sim/check_korayem.py" "$out/korayem.xml" "$out/korayem.urdf" "$out/korayem.json") ;;
    *)
      cmd=("$python" "$root/sim/check_closed_loop.py" "$out/$name.xml" "$out/$name.json") ;;
  esac
  # In target/sim: MuJoCo writes MUJOCO_LOG.TXT into the working directory on a warning.
  if (cd "$out" && "${cmd[@]}"); then passed=$((passed + 1)); else failed=$((failed + 1)); fi
done
echo "sim checks took $(( $(date +%s) - start )) s"
echo "sim: $passed passed, $failed failed"
[ "$failed" = 0 ]
