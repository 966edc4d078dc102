#!/usr/bin/env bash
# The simulator checks (issues 14, 28): every exported model loaded and checked inside MuJoCo and
# Pinocchio against our kinematics and dynamics, its start (keyframes, limits) checked and each
# keyframe rendered offscreen to target/sim/renders/MODEL-KEY.png. Called by .ci/run.
#   sim/run.sh            all models
#   sim/run.sh MODEL...   some of lenarcic, suh, korayem
# Installs the pinned simulators into target/sim-venv on first use (sim/setup.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
start=$(date +%s)
python="$(bash sim/setup.sh)"
out="$root/target/sim"
renders="$out/renders"
mkdir -p "$out" "$renders"
# Offscreen rendering on the CPU: OSMesa (apt libosmesa6, installed when missing), or EGL when
# MUJOCO_GL=egl is set and the machine has it.
if [ -z "${MUJOCO_GL:-}" ]; then
  if ! ldconfig -p | grep -q 'libOSMesa\.so'; then
    echo "installing libosmesa6 (apt) for offscreen rendering" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libosmesa6 >/dev/null 2>&1 ||
      { apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libosmesa6 >/dev/null; }
  fi
  export MUJOCO_GL=osmesa PYOPENGL_PLATFORM=osmesa
fi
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
  "$xtask" urdf "$model" "${design[@]}" --out "$out/$name.urdf"
  case "$model" in
    korayem)
      checks=("check_korayem.py $out/korayem.xml $out/korayem.urdf $out/korayem.json"
              "check_pinocchio.py $out/korayem.xml $out/korayem.json") ;;
    *)
      checks=("check_closed_loop.py $out/$name.xml $out/$name.json"
              "check_pinocchio.py $out/$name.xml $out/$name.json $out/$name.urdf") ;;
  esac
  checks+=("check_start.py $out/$name.xml $out/$name.json $renders")
  for c in "${checks[@]}"; do
    read -r -a args <<< "$c"
    # In target/sim: MuJoCo writes MUJOCO_LOG.TXT into the working directory on a warning.
    if (cd "$out" && "$python" "$root/sim/${args[0]}" "${args[@]:1}"); then
      passed=$((passed + 1))
    else
      failed=$((failed + 1))
    fi
  done
done
echo "sim checks took $(( $(date +%s) - start )) s"
echo "sim: $passed passed, $failed failed"
[ "$failed" = 0 ]
