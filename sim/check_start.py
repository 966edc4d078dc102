"""Every model starts right and is seen without a display (issue 28), inside MuJoCo.

Usage: python check_start.py MODEL.xml REFERENCE.json RENDER_DIR

* At load (qpos0) and at the keyframe `home`: no joint-limit constraint is active and every
  limited joint lies strictly inside its range; `home` is qpos0.
* Every keyframe (home and the papers' poses): every loop closure (the reference's site pairs)
  within CLOSURE_TOL m after mj_forward, every limited joint within its range.
* Closed loops: held at `home` by its own ctrl for HOLD_TIME s, no body turns by more than
  HOLD_TOL rad (the model does not fall out of its start).
* Each keyframe rendered offscreen (MUJOCO_GL=egl or osmesa) to RENDER_DIR/MODEL-KEY.png.
Prints the worst figures and exits non-zero on any failure.
"""

import json
import os
import struct
import sys
import time
import zlib

import mujoco
import numpy as np

CLOSURE_TOL = 1e-9
HOLD_TIME = 0.5
HOLD_TOL = 1e-3
WIDTH, HEIGHT = 640, 480


def write_png(path, rgb):
    """An 8-bit RGB PNG (the standard library's zlib; no imaging package needed)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(png)
    os.replace(tmp, path)


def limit_rows(d):
    return int(np.sum(d.efc_type[: d.nefc] == int(mujoco.mjtConstraint.mjCNSTR_LIMIT_JOINT)))


def range_margin(m, d):
    """The smallest distance (rad or m) of a limited hinge or slide to its range's ends, and the
    joint."""
    worst, name = np.inf, None
    for j in range(m.njnt):
        kinds = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
        if not m.jnt_limited[j] or int(m.jnt_type[j]) not in kinds:
            continue
        x = d.qpos[m.jnt_qposadr[j]]
        lo, hi = m.jnt_range[j]
        margin = min(x - lo, hi - x)
        if margin < worst:
            worst, name = margin, m.joint(j).name
    return worst, name


def closure_error(d, closures):
    return max((np.linalg.norm(d.site(a).xpos - d.site(b).xpos) for a, b in closures), default=0.0)


def body_angle(q1, q2):
    c = np.empty(4)
    mujoco.mju_negQuat(c, q1)
    r = np.empty(4)
    mujoco.mju_mulQuat(r, c, q2)
    return 2.0 * np.arctan2(np.linalg.norm(r[1:]), abs(r[0]))


def camera_for(m, d):
    """A free camera looking at the bounding sphere of the model's geoms (the floor left out)."""
    pts = []
    for g in range(m.ngeom):
        if m.geom_type[g] == int(mujoco.mjtGeom.mjGEOM_PLANE):
            continue
        pts.append(d.geom_xpos[g] + m.geom_rbound[g] * np.eye(3))
        pts.append(d.geom_xpos[g] - m.geom_rbound[g] * np.eye(3))
    pts = np.vstack(pts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = 0.5 * (lo + hi)
    cam.distance = 1.3 * np.linalg.norm(hi - lo) / (2 * np.tan(np.radians(m.vis.global_.fovy) / 2))
    # From the front left and a little above: for all three models the side the mechanism
    # faces (Lenarčič's legs extend along -x from the base plate, Korayem's arm hangs on the -y
    # side of the torso).
    cam.azimuth = 45.0
    cam.elevation = -15.0
    return cam


def main():
    model_path, ref_path, render_dir = sys.argv[1:4]
    start = time.time()
    m = mujoco.MjModel.from_xml_path(model_path)
    with open(ref_path) as f:
        ref = json.load(f)
    name = os.path.splitext(os.path.basename(model_path))[0]
    closures = ref.get("closures", [])
    keys = [m.key(k).name for k in range(m.nkey)]
    d = mujoco.MjData(m)
    ok = True
    # At load.
    mujoco.mj_forward(m, d)
    rows, (margin, joint) = limit_rows(d), range_margin(m, d)
    good = rows == 0 and margin > 0 and closure_error(d, closures) <= CLOSURE_TOL
    ok &= good
    print(f"  at load: {rows} limit rows active, smallest range margin {margin:.3g} ({joint}), closure "
          f"{closure_error(d, closures):.3e} m {'ok' if good else 'FAIL'}")
    if "home" not in keys:
        print("  FAIL: no keyframe `home`")
        ok = False
    else:
        home = m.key("home")
        diff = float(np.max(np.abs(home.qpos - m.qpos0)))
        good = diff <= 1e-15
        ok &= good
        print(f"  keyframe home = qpos0 to {diff:.1e} {'ok' if good else 'FAIL'}")
    renderer = mujoco.Renderer(m, HEIGHT, WIDTH)
    os.makedirs(render_dir, exist_ok=True)
    worst_c = 0.0
    for k in keys:
        mujoco.mj_resetDataKeyframe(m, d, m.key(k).id)
        mujoco.mj_forward(m, d)
        rows, (margin, joint) = limit_rows(d), range_margin(m, d)
        c = closure_error(d, closures)
        worst_c = max(worst_c, c)
        inside = margin > 0 if k == "home" else margin >= 0
        good = c <= CLOSURE_TOL and inside and (rows == 0 or k != "home")
        ok &= good
        if not good:
            print(f"    keyframe {k}: closure {c:.3e} m, {rows} limit rows, range margin {margin:.3g} ({joint}) FAIL")
        renderer.update_scene(d, camera=camera_for(m, d))
        write_png(os.path.join(render_dir, f"{name}-{k}.png"), renderer.render())
    print(f"  {len(keys)} keyframes ({', '.join(keys)}): worst closure {worst_c:.3e} m [tol {CLOSURE_TOL:g}], "
          f"rendered to {render_dir}/{name}-KEY.png")
    if closures and "home" in keys:
        mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
        mujoco.mj_forward(m, d)
        start_q = {m.body(b).name: d.xquat[b].copy() for b in range(1, m.nbody)}
        worst = 0.0
        for _ in range(int(round(HOLD_TIME / m.opt.timestep))):
            mujoco.mj_step(m, d)
        for b in range(1, m.nbody):
            worst = max(worst, body_angle(start_q[m.body(b).name], d.xquat[b]))
        good = worst < HOLD_TOL
        ok &= good
        print(f"  held at home by its ctrl for {HOLD_TIME} s: largest body turn {worst:.3e} rad "
              f"[tol {HOLD_TOL:g}] {'ok' if good else 'FAIL'}")
    renderer.close()
    print(f"  {time.time() - start:.1f} s")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
