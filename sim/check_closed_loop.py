"""Static and dynamic checks of a closed-loop MJCF model (lenarcic or suh) inside MuJoCo.

Usage: python check_closed_loop.py MODEL.xml REFERENCE.json

The reference data comes from our kinematics (`cargo xtask mjcf MODEL --poses N`):
* static: at every pose, every joint of the model is set from our inverse kinematics, then
  mj_forward; every loop closure (the two sites of each equality connect) must coincide to
  STATIC_TOL m and every listed body's orientation equal ours to STATIC_TOL rad;
* dynamic: from the default configuration, the actuators are commanded to a pose's lengths (a
  linear ramp over RAMP_TIME s, then held) and the model simulated for SIM_TIME s; over the last
  HOLD_TIME s every listed body must stay within DYNAMIC_TOL rad of the assembly our direct
  kinematics gives for those lengths (Lenarčič: the unique workspace assembly; Suh: the assembly
  tracked from the default configuration along the same ramp). The settling time is counted
  from the end of the ramp.
Prints the worst figures and exits non-zero on any failure.
"""

import json
import sys
import time

import mujoco
import numpy as np

STATIC_TOL = 1e-9
DYNAMIC_TOL = 1e-3
SIM_TIME = 3.0
HOLD_TIME = 0.5
RAMP_TIME = 0.5  # the commands move linearly from the default configuration's values over this time
SAMPLE_EVERY = 4  # steps between error samples in the dynamic run


def quat_angle(q1, q2):
    """Geodesic angle (rad) between two unit quaternions [w, x, y, z]."""
    d = abs(float(np.dot(q1, q2)))
    # atan2 form: accurate near 0, unlike acos.
    c = np.empty(4)
    mujoco.mju_negQuat(c, np.asarray(q1, dtype=float))
    r = np.empty(4)
    mujoco.mju_mulQuat(r, c, np.asarray(q2, dtype=float))
    return 2.0 * np.arctan2(np.linalg.norm(r[1:]), abs(r[0])) if d > 0 else np.pi


def closure_error(m, d, closures):
    worst = 0.0
    for s1, s2 in closures:
        e = np.linalg.norm(d.site(s1).xpos - d.site(s2).xpos)
        worst = max(worst, e)
    return worst


def equality_rows_error(d):
    rows = d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    return float(np.max(np.abs(d.efc_pos[: d.nefc][rows]))) if rows.any() else 0.0


def orientation_error(d, bodies, frame=None):
    """Largest angle between a body's orientation and ours; ours are in the frame of body
    `frame` (the model's base) when given, else in the world."""
    worst = 0.0
    for b, q in bodies.items():
        expected = np.asarray(q, dtype=float)
        if frame is not None:
            e = np.empty(4)
            mujoco.mju_mulQuat(e, d.body(frame).xquat, expected)
            expected = e
        worst = max(worst, quat_angle(d.body(b).xquat, expected))
    return worst


def set_qpos(m, d, qpos):
    seen = set()
    for name, values in qpos.items():
        j = m.joint(name)
        adr = m.jnt_qposadr[j.id]
        d.qpos[adr : adr + len(values)] = values
        seen.add(j.id)
    missing = [m.joint(i).name for i in range(m.njnt) if i not in seen]
    if missing:
        raise SystemExit(f"FAIL: the reference poses leave joints unset: {missing}")


def static(m, ref):
    d = mujoco.MjData(m)
    worst_c = worst_e = worst_o = 0.0
    for pose in ref["static"]:
        mujoco.mj_resetData(m, d)
        set_qpos(m, d, pose["qpos"])
        mujoco.mj_forward(m, d)
        worst_c = max(worst_c, closure_error(m, d, ref["closures"]))
        worst_e = max(worst_e, equality_rows_error(d))
        worst_o = max(worst_o, orientation_error(d, pose["bodies"], ref.get("frame_body")))
    n = len(ref["static"])
    ok = worst_c <= STATIC_TOL and worst_e <= STATIC_TOL and worst_o <= STATIC_TOL
    print(f"  static  ({n} poses): worst closure error {worst_c:.3e} m (efc_pos {worst_e:.3e}), "
          f"worst orientation error {worst_o:.3e} rad [tol {STATIC_TOL:g}] {'ok' if ok else 'FAIL'}")
    return ok


def dynamic(m, ref):
    d = mujoco.MjData(m)
    dt = m.opt.timestep
    steps = int(round(SIM_TIME / dt))
    hold_from = SIM_TIME - HOLD_TIME
    worst_hold = worst_closure = worst_settle = 0.0
    ok = True
    for k, pose in enumerate(ref["dynamic"]):
        mujoco.mj_resetData(m, d)
        mujoco.mj_forward(m, d)
        names = list(pose["ctrl"])
        ids = [d.actuator(n).id for n in names]
        start_ctrl = np.array([d.actuator(n).length[0] for n in names])
        goal = np.array([pose["ctrl"][n] for n in names])
        settled_at = 0.0
        hold_err = 0.0
        hold_closure = 0.0
        for i in range(1, steps + 1):
            d.ctrl[ids] = start_ctrl + (goal - start_ctrl) * min(d.time / RAMP_TIME, 1.0)
            mujoco.mj_step(m, d)
            if i % SAMPLE_EVERY and i != steps:
                continue
            t = i * dt
            e = orientation_error(d, pose["bodies"], ref.get("frame_body"))
            if e >= DYNAMIC_TOL:
                settled_at = max(t - RAMP_TIME, 0.0)
            if t >= hold_from - 1e-12:
                hold_err = max(hold_err, e)
                hold_closure = max(hold_closure, closure_error(m, d, ref["closures"]))
        good = hold_err < DYNAMIC_TOL and np.isfinite(hold_err)
        ok &= good
        if not good:
            print(f"    pose {k}: orientation error {hold_err:.3e} rad over the last {HOLD_TIME} s FAIL")
        worst_hold = max(worst_hold, hold_err)
        worst_closure = max(worst_closure, hold_closure)
        worst_settle = max(worst_settle, settled_at)
    n = len(ref["dynamic"])
    print(f"  dynamic ({n} commanded poses, {SIM_TIME} s at dt {dt:g} s): worst orientation error over the "
          f"last {HOLD_TIME} s {worst_hold:.3e} rad [tol {DYNAMIC_TOL:g}], worst settling time {worst_settle:.3f} s, "
          f"worst closure error {worst_closure:.3e} m {'ok' if ok else 'FAIL'}")
    return ok


def main():
    model_path, ref_path = sys.argv[1], sys.argv[2]
    start = time.time()
    m = mujoco.MjModel.from_xml_path(model_path)
    with open(ref_path) as f:
        ref = json.load(f)
    print(f"{ref['model']}: {model_path} (MuJoCo {mujoco.__version__}; nq {m.nq}, nv {m.nv}, "
          f"neq {m.neq}, nu {m.nu})")
    ok = static(m, ref)
    ok &= dynamic(m, ref)
    print(f"  {time.time() - start:.1f} s")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
