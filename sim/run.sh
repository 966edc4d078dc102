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
# The test profile: its dependencies are the ones `cargo test --workspace` builds next in CI.
cargo build --quiet --profile test -p xtask
xtask="${CARGO_TARGET_DIR:-$root/target}/debug/xtask"
models=("$@")
[ ${#models[@]} -gt 0 ] || models=(lenarcic suh korayem)
passed=0 failed=0
for model in "${models[@]}"; do
  "$xtask" mjcf "$model" --poses 100 --out "$out/$model.xml" --reference "$out/$model.json"
  case "$model" in
    korayem)
      "$xtask" urdf korayem > "$out/korayem.urdf.tmp" && mv "$out/korayem.urdf.tmp" "$out/korayem.urdf"
      cmd=("$python" sim/check_korayem.py "$out/korayem.xml" "$out/korayem.urdf" "$out/korayem.json") ;;
    *)
      cmd=("$python" sim/check_closed_loop.py "$out/$model.xml" "$out/$model.json") ;;
  esac
  if "${cmd[@]}"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
done
echo "sim checks took $(( $(date +%s) - start )) s"
echo "sim: $passed passed, $failed failed"
[ "$failed" = 0 ]
