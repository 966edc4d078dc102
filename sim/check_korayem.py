"""Korayem's arm in MuJoCo (the MJCF export) and in Pinocchio (the URDF export) against our
dynamics, at the random states of the reference data (`cargo xtask mjcf korayem --poses N`).

Usage: python check_korayem.py MODEL.xml ARM.urdf REFERENCE.json

* MuJoCo: mj_inverse equals our RNEA to TORQUE_TOL N m and the mass matrix (mj_fullM of qM) our
  CRBA to MASS_TOL; comparable because the model has no armature, damping, friction loss or
  stiffness, the joint-limit constraints are disabled (mjDSBL_CONSTRAINT), and gravity is the
  same vector (checked here against the reference's).
* Pinocchio: the URDF's dh_frame_1..6 frames equal our forward kinematics (FK_TOL m and rad),
  pin.rnea our RNEA and pin.crba our CRBA to the same tolerances, gravity set to ours.
Prints the worst differences and exits non-zero on failure.
"""

import json
import sys

import mujoco
import numpy as np
import pinocchio as pin

TORQUE_TOL = 1e-9
MASS_TOL = 1e-12
FK_TOL = 1e-12


def quat_to_matrix(q):
    r = np.empty(9)
    mujoco.mju_quat2Mat(r, np.asarray(q, dtype=float))
    return r.reshape(3, 3)


def rotation_angle(r):
    c = (np.trace(r) - 1.0) / 2.0
    s = 0.5 * np.linalg.norm([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return float(np.arctan2(s, c))


def check_mujoco(path, ref):
    m = mujoco.MjModel.from_xml_path(path)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    assert not m.dof_armature.any() and not m.dof_damping.any() and not m.dof_frictionloss.any()
    world = quat_to_matrix(ref["world_from_base"]["quat"])
    g_world = world @ np.asarray(ref["gravity_base"])
    assert np.allclose(m.opt.gravity, g_world, atol=1e-15), (m.opt.gravity, g_world)
    d = mujoco.MjData(m)
    worst_tau = worst_m = worst_p = worst_r = 0.0
    full = np.zeros((m.nv, m.nv))
    wpos = np.asarray(ref["world_from_base"]["pos"])
    for s in ref["states"]:
        d.qpos[:] = s["q"]
        d.qvel[:] = s["qd"]
        d.qacc[:] = s["qdd"]
        mujoco.mj_inverse(m, d)
        for k, f in enumerate(s["dh_frames"], start=1):
            site = d.site(f"dh_frame_{k}")
            worst_p = max(worst_p, float(np.max(np.abs(site.xpos - (world @ np.asarray(f["pos"]) + wpos)))))
            r = world @ quat_to_matrix(f["quat"])
            worst_r = max(worst_r, rotation_angle(site.xmat.reshape(3, 3).T @ r))
        worst_tau = max(worst_tau, float(np.max(np.abs(d.qfrc_inverse - s["tau"]))))
        mujoco.mj_fullM(m, d, full)
        worst_m = max(worst_m, float(np.max(np.abs(full - np.asarray(s["mass_matrix"])))))
    ok = worst_tau <= TORQUE_TOL and worst_m <= MASS_TOL and worst_p <= FK_TOL and worst_r <= FK_TOL
    print(f"  MuJoCo {mujoco.__version__} (MJCF, {len(ref['states'])} states): worst frame error {worst_p:.3e} m, "
          f"{worst_r:.3e} rad [tol {FK_TOL:g}], worst |mj_inverse - RNEA| "
          f"{worst_tau:.3e} N m [tol {TORQUE_TOL:g}], worst |qM - CRBA| {worst_m:.3e} [tol {MASS_TOL:g}] "
          f"{'ok' if ok else 'FAIL'}")
    return ok


def check_pinocchio(path, ref):
    """The URDF, or the MJCF (`.xml`, `sim/check_pinocchio.py`), in Pinocchio."""
    mjcf = path.endswith(".xml")
    model = pin.buildModelFromMJCF(path) if mjcf else pin.buildModelFromUrdf(path)
    data = model.createData()
    world = quat_to_matrix(ref["world_from_base"]["quat"])
    wpos = np.asarray(ref["world_from_base"]["pos"])
    model.gravity.linear = world @ np.asarray(ref["gravity_base"])
    frames = [model.getFrameId(f"dh_frame_{k}") for k in range(1, 7)]
    worst_p = worst_r = worst_tau = worst_m = 0.0
    for s in ref["states"]:
        q = np.asarray(s["q"])
        pin.framesForwardKinematics(model, data, q)
        for fid, f in zip(frames, s["dh_frames"]):
            o = data.oMf[fid]
            p = world @ np.asarray(f["pos"]) + wpos
            r = world @ quat_to_matrix(f["quat"])
            worst_p = max(worst_p, float(np.max(np.abs(o.translation - p))))
            worst_r = max(worst_r, rotation_angle(o.rotation.T @ r))
        tau = pin.rnea(model, data, q, np.asarray(s["qd"]), np.asarray(s["qdd"]))
        worst_tau = max(worst_tau, float(np.max(np.abs(tau - s["tau"]))))
        mm = pin.crba(model, data, q)
        mm = np.triu(mm) + np.triu(mm, 1).T
        worst_m = max(worst_m, float(np.max(np.abs(mm - np.asarray(s["mass_matrix"])))))
    ok = worst_p <= FK_TOL and worst_r <= FK_TOL and worst_tau <= TORQUE_TOL and worst_m <= MASS_TOL
    print(f"  Pinocchio {pin.__version__} ({'MJCF' if mjcf else 'URDF'}): worst frame error {worst_p:.3e} m, {worst_r:.3e} rad "
          f"[tol {FK_TOL:g}], worst |rnea - RNEA| {worst_tau:.3e} N m, worst |crba - CRBA| {worst_m:.3e} "
          f"{'ok' if ok else 'FAIL'}")
    return ok


def main():
    mjcf, urdf, ref_path = sys.argv[1:4]
    with open(ref_path) as f:
        ref = json.load(f)
    print(f"korayem: {mjcf}, {urdf}")
    ok = check_mujoco(mjcf, ref)
    ok &= check_pinocchio(urdf, ref)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
