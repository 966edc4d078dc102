"""The browser test of the 3D views (issue 26), run by view/check.sh.

Usage: check_view.py SCREENS_DIR PAGE:PARTS [PAGE:PARTS ...]

Each page (an HTML file of `cargo xtask view`) is opened in the system's headless chromium
(WebGL on SwiftShader), a fresh profile each, and checked:
  * no console error (the browser log's SEVERE entries) and nothing loaded over the network;
  * the WebGL canvas is not blank (the luminance variance of its pixels);
  * the scene holds PARTS parts, and as many meshes are drawn (window.viewState);
  * moving the pose slider to its last pose changes the rendered pixels;
  * on an animated page, play advances the pose and pause stops it.
Screenshots of the first and last pose go to SCREENS_DIR. The open-and-render time (from the
navigation to the first frame drawn, window.viewState.ready) and the file size are printed.
The last line is "N passed, M failed".
"""

import os
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver")
FLAGS = [
    "--headless=new",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--window-size=1280,800",
]

# The canvas's pixels, 160 x 100, as luminance: variance, and the fraction of pixels that differ
# by more than 8 (of 255) from the previous call's.
PIXELS_JS = """
const src = document.querySelector('#view canvas');
const c = document.createElement('canvas'); c.width = 160; c.height = 100;
const g = c.getContext('2d'); g.drawImage(src, 0, 0, 160, 100);
const d = g.getImageData(0, 0, 160, 100).data;
const lum = new Float64Array(160 * 100);
for (let i = 0; i < lum.length; i++) lum[i] = 0.299 * d[4*i] + 0.587 * d[4*i+1] + 0.114 * d[4*i+2];
let mean = 0; for (const v of lum) mean += v; mean /= lum.length;
let variance = 0; for (const v of lum) variance += (v - mean) ** 2; variance /= lum.length;
let changed = null;
if (window.__previous) { changed = 0; for (let i = 0; i < lum.length; i++) if (Math.abs(lum[i] - window.__previous[i]) > 8) changed++; changed /= lum.length; }
window.__previous = lum;
return [variance, changed];
"""


def driver_for(profile):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for f in FLAGS:
        options.add_argument(f)
    options.add_argument("--user-data-dir=" + profile)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)


def wait_for(driver, script, timeout=30.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if driver.execute_script(script):
            return True
        time.sleep(0.02)
    return False


def check_self_contained(driver, check):
    """The page fetched nothing and logged no error (both pages' last checks)."""
    loaded = driver.execute_script("return performance.getEntriesByType('resource').map(e => e.name);")
    check("nothing loaded", loaded == [], ", ".join(loaded))
    errors = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
    check("no console error", not errors, "; ".join(e.get("message", "") for e in errors)[:500])


def check_page(page, parts, screens, results):
    name = os.path.splitext(os.path.basename(page))[0]
    size = os.path.getsize(page)

    def check(what, ok, detail=""):
        results.append(ok)
        print(f"  {'ok  ' if ok else 'FAIL'} {name}: {what}{(' (' + detail + ')') if detail else ''}")

    with tempfile.TemporaryDirectory(prefix="view-profile-") as profile:
        driver = driver_for(profile)
        try:
            t0 = time.monotonic()
            driver.get("file://" + os.path.abspath(page))
            ready = wait_for(driver, "return !!(window.viewState && window.viewState.ready);")
            elapsed = time.monotonic() - t0
            check("first frame drawn", ready, f"open and render {elapsed:.2f} s, {size / 1e6:.2f} MB")
            in_page = driver.execute_script("return window.viewState && window.viewState.readyMs;") or 0
            t = driver.execute_script("return window.viewState && window.viewState.timings;") or {}
            steps = " ".join(f"{k}={v:.0f}" for k, v in t.items())
            print(f"  measure {name}: bytes={size} open_render_s={elapsed:.3f} in_page_ready_ms={in_page:.0f} ({steps} ms)")
            if not ready:
                for entry in driver.get_log("browser"):
                    print("    console:", entry.get("level"), entry.get("message"))
                return
            state = driver.execute_script("return window.viewState;")
            variance, _ = driver.execute_script(PIXELS_JS)
            check("canvas not blank", variance > 20.0, f"luminance variance {variance:.1f}")
            check("parts", state["parts"] == parts and state["meshes"] == parts,
                  f"{state['parts']} parts, {state['meshes']} meshes, expected {parts}")
            driver.save_screenshot(os.path.join(screens, f"{name}-first.png"))
            last = state["poses"] - 1
            driver.execute_script(
                "const s = document.getElementById('slider'); s.value = String(arguments[0]);"
                "s.dispatchEvent(new Event('input'));", last)
            moved = driver.execute_script("return window.viewState.pose;")
            _, changed = driver.execute_script(PIXELS_JS)
            check("pose slider changes the picture", moved == last and changed is not None and changed > 0.002,
                  f"pose {moved} of {last}, {100 * (changed or 0):.2f}% of pixels changed")
            driver.save_screenshot(os.path.join(screens, f"{name}-last.png"))
            if driver.execute_script("return !document.getElementById('play').hidden;"):
                driver.execute_script("document.getElementById('slider').value = '0';"
                                      "document.getElementById('slider').dispatchEvent(new Event('input'));"
                                      "document.getElementById('play').click();")
                advanced = wait_for(driver, "return window.viewState.pose > 1;", 5.0)
                driver.execute_script("document.getElementById('play').click();")
                at = driver.execute_script("return window.viewState.pose;")
                time.sleep(0.4)
                still = driver.execute_script("return window.viewState.pose;") == at
                check("play advances, pause stops", advanced and still, f"paused at pose {at}")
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
    for spec in argv[2:]:
        page, parts = spec.rsplit(":", 1)
        check_page(page, int(parts), screens, results)
    passed = sum(results)
    print(f"{passed} passed, {len(results) - passed} failed")
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
