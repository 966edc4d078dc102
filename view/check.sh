#!/usr/bin/env bash
# The browser test of the 3D views (issue 26), called by .ci/run: writes the views of the three
# mechanisms on the papers' designs and one on a front design of the exploration
# (docs/explore/lenarcic/designs/), opens each in the system's headless chromium (WebGL on
# SwiftShader) and checks it (view/check_view.py: no console error, nothing loaded, canvas not
# blank, the expected part count, the pose slider changes the picture, play and pause); then the
# committed exploration report docs/explore/lenarcic/report.html (view/check_report.py: the front
# points against summary.json, hover and click show a front design and its 3D view, an axis
# dropdown redraws the plot, no console error, nothing loaded).
# Screenshots go to target/view-screens/, the pages to target/view/.
#   view/check.sh
# Installs chromium and chromium-driver with apt when missing, and the pinned selenium of
# view/requirements.txt into target/view-venv (redone when the requirements change).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
  echo "installing chromium and chromium-driver (apt) for the browser test" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium chromium-driver >/dev/null 2>&1 ||
    { apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium chromium-driver >/dev/null; }
fi
venv="$target/view-venv"
req="$root/view/requirements.txt"
stamp="$venv/.requirements.sha256"
want="$(sha256sum "$req" | cut -d' ' -f1)"
python="${PYTHON:-$(command -v python3.11 || command -v python3)}"
if ! { [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; }; then
  echo "creating view venv: $venv ($("$python" --version 2>&1))" >&2
  rm -rf "$venv"
  "$python" -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --no-input -r "$req" >&2
  echo "$want" > "$stamp.tmp" && mv "$stamp.tmp" "$stamp"
fi
# XTASK names an xtask binary already built (.ci/run passes the one `cargo test --workspace`
# built); without it, the test-profile build.
if [ -n "${XTASK:-}" ]; then
  xtask="$XTASK"
else
  cargo build --quiet --profile test -p xtask
  xtask="$target/debug/xtask"
fi
pages="$target/view"
front="docs/explore/lenarcic/designs/front_00015.json"
"$xtask" view --mechanism lenarcic --out "$pages/lenarcic.html"
"$xtask" view --mechanism suh --out "$pages/suh.html"
"$xtask" view --mechanism korayem --out "$pages/korayem.html"
"$xtask" view --mechanism lenarcic --design "$front" --out "$pages/lenarcic-$(basename "$front" .json).html"
# Selenium is given the system's browser and driver: its manager must download nothing.
export SE_OFFLINE=true SE_AVOID_STATS=true
# The part counts are the scenes' (parallel_shoulder::scene: 19, actuated_arm::scene: 21,
# serial_arm_dh::korayem::scene: 15, each asserted by its doc test).
"$venv/bin/python" view/check_view.py "$target/view-screens" \
  "$pages/lenarcic.html:19" "$pages/suh.html:21" "$pages/korayem.html:15" \
  "$pages/lenarcic-$(basename "$front" .json).html:19"
"$venv/bin/python" view/check_report.py "$target/view-screens" docs/explore/lenarcic/report.html
