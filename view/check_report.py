"""The browser test of an exploration's report.html (issue 26), run by view/check.sh.

Usage: check_report.py SCREENS_DIR REPORT.html [REPORT.html ...]

Each report (written by `cargo xtask explore` beside its summary.json) is opened in the
system's headless chromium (the flags and driver of check_view.py) and checked:
  * no console error and nothing loaded over the network;
  * the scatter holds as many front points as summary.json's front_size, and one point per
    feasible, refined and paper's design (window.reportState.counts against the drawn points);
  * hovering a front point (mouse events dispatched on it) shows its tooltip with the design's label; clicking it shows that
    design (window.reportState.selected is its label, its design-file link is there) and its 3D
    view (the WebGL canvas is not blank, the scene is that design's: the view is mounted again);
  * changing the x-axis dropdown redraws the scatter (the points move).
Screenshots go to SCREENS_DIR/report-<folder>-*.png. The last line is "N passed, M failed".
"""

import json
import os
import sys
import tempfile
import time

from check_view import PIXELS_JS, check_self_contained, driver_for, wait_for

# The centres of the drawn points of one set, in drawing order.
POINTS_JS = """
return [...document.querySelectorAll('#plot .pt[data-set="' + arguments[0] + '"]')].map(e => {
  const b = e.getBBox(); return [e.dataset.label, b.x + b.width / 2, b.y + b.height / 2];
});
"""


def check_report(page, screens, results):
    folder = os.path.basename(os.path.dirname(os.path.abspath(page)))
    name = f"report-{folder}"
    size = os.path.getsize(page)
    with open(os.path.join(os.path.dirname(page), "summary.json")) as f:
        summary = json.load(f)

    def check(what, ok, detail=""):
        results.append(ok)
        print(f"  {'ok  ' if ok else 'FAIL'} {name}: {what}{(' (' + detail + ')') if detail else ''}")

    with tempfile.TemporaryDirectory(prefix="report-profile-") as profile:
        driver = driver_for(profile)
        try:
            t0 = time.monotonic()
            driver.get("file://" + os.path.abspath(page))
            ready = wait_for(driver, "return !!(window.reportState && window.reportState.ready"
                             " && (!window.reportState.scenes || (window.viewState && window.viewState.ready)));")
            elapsed = time.monotonic() - t0
            check("report drawn", ready, f"open and render {elapsed:.2f} s, {size / 1e6:.2f} MB")
            in_page = driver.execute_script("return window.reportState && window.reportState.readyMs;") or 0
            print(f"  measure {name}: bytes={size} open_render_s={elapsed:.3f} in_page_ready_ms={in_page:.0f}")
            if not ready:
                for entry in driver.get_log("browser"):
                    print("    console:", entry.get("level"), entry.get("message"))
                return
            state = driver.execute_script("return window.reportState;")
            counts, drawn = state["counts"], state["drawn"]
            check("front points", counts["front"] == summary["front_size"] == drawn["front"],
                  f"{drawn['front']} drawn, {counts['front']} in the page, front_size {summary['front_size']}")
            check("paper's and refined designs marked",
                  drawn["paper"] == counts["paper"] == 1 and drawn["refined"] == counts["refined"]
                  == len(summary["refinements"]),
                  f"paper {drawn['paper']}, refined {drawn['refined']} of {len(summary['refinements'])}")
            check("feasible designs drawn", counts["front"] + counts["feasible"] == summary["feasible"]
                  and drawn["feasible"] == counts["feasible"],
                  f"{drawn['feasible']} + {drawn['front']} of {summary['feasible']} feasible")
            scenes = state["scenes"]
            driver.save_screenshot(os.path.join(screens, f"{name}-first.png"))

            front = driver.execute_script(POINTS_JS, "front")
            label = front[len(front) // 2][0]
            # Events dispatched on the point itself: a refined design may be drawn over it.
            point = f'document.querySelector(\'#plot .pt[data-set="front"][data-label="{label}"]\')'
            driver.execute_script(
                f"const p = {point}, b = p.getBoundingClientRect();"
                "p.dispatchEvent(new MouseEvent('mouseenter', { clientX: b.x + b.width / 2, clientY: b.y + b.height / 2 }));")
            tip = driver.execute_script("const t = document.getElementById('tip'); return t.hidden ? '' : t.textContent;")
            check("hovering a front point shows it", ("design " + label + " ") in tip,
                  tip[:80].replace("\n", " "))
            driver.execute_script(f"{point}.dispatchEvent(new MouseEvent('click', {{ bubbles: true }}));")
            shown = wait_for(driver, f"return window.reportState.selected === {json.dumps(label)}"
                             " && (!window.reportState.scenes || window.viewState.ready);", 10.0)
            link = driver.execute_script("const a = document.querySelector('#details a'); return a ? a.getAttribute('href') : null;")
            check("clicking a front point selects it", shown and link is not None
                  and os.path.exists(os.path.join(os.path.dirname(page), link)), f"selected {label}, link {link}")
            if scenes:
                variance, _ = driver.execute_script(PIXELS_JS)
                renders = driver.execute_script("return window.viewState.renders;")
                hidden = driver.execute_script("return document.getElementById('noview').hidden;")
                viewing = driver.execute_script("return window.reportState.viewing;")
                check("its 3D view is drawn", variance > 20.0 and hidden and renders >= 1 and viewing == label,
                      f"scene of {viewing}, luminance variance {variance:.1f}, {renders} renders, {scenes} scenes")
            driver.save_screenshot(os.path.join(screens, f"{name}-selected.png"))

            before = driver.execute_script(POINTS_JS, "front")
            x_before = driver.execute_script("return window.reportState.x;")
            driver.execute_script(
                "const s = document.getElementById('xaxis');"
                "const o = [...s.options].find(o => +o.value !== window.reportState.x && +o.value !== window.reportState.y);"
                "s.value = o.value; s.dispatchEvent(new Event('change'));")
            after = driver.execute_script(POINTS_JS, "front")
            x_after = driver.execute_script("return window.reportState.x;")
            moved = sum(1 for a, b in zip(before, after) if abs(a[1] - b[1]) > 0.5)
            check("changing the x axis redraws the plot", x_after != x_before and len(after) == len(before) and moved > 0,
                  f"x column {x_before} -> {x_after}, {moved} of {len(after)} front points moved")
            driver.save_screenshot(os.path.join(screens, f"{name}-axis.png"))

            check_self_contained(driver, check)
        finally:
            driver.quit()


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    screens = argv[1]
    os.makedirs(screens, exist_ok=True)
    results = []
    for page in argv[2:]:
        check_report(page, screens, results)
    passed = sum(results)
    print(f"{passed} passed, {len(results) - passed} failed")
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
