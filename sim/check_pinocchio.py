"""Every MJCF export in Pinocchio (issue 28), against our kinematics and dynamics.

Usage: python check_pinocchio.py MODEL.xml REFERENCE.json [TREE.urdf]

Pinocchio's MJCF parser (`buildModelAndLegacyConstraintsFromMJCF`) reads the tree (inertias from
the explicit `<inertial>` of every body, the joints' `ref` as the placement's zero, the slides'
armature) and turns each `equality connect` into a `RigidConstraintModel` of type CONTACT_3D
between the two sites' joints: every loop of both closed-loop models is a point-on-point
closure, which Pinocchio represents exactly, so no loop is left out.

Closed loops (lenarcic, suh), at our inverse kinematics' poses (`qpos` of the reference):
* static: every closure residual |oMc1 - oMc2| within CLOSURE_TOL m, every body's orientation
  equal to ours to ORIENT_TOL rad;
* constrained dynamics, at rest (v = 0, no actuator force, gravity): Pinocchio's
  `constraintDynamics` (hard constraints) against the same problem solved from MuJoCo's model,
  its mass matrix (mj_fullM), bias forces and the equality rows' Jacobian: the KKT system
  [M Jᵀ; J 0] [q̈; -λ] = [-b; 0], by least squares. The two share no code: the relative
  difference of q̈ must be within DYN_TOL, the closure acceleration J q̈ within ACC_TOL, and
  Pinocchio's mass matrix equal MuJoCo's to MASS_TOL. MuJoCo's own (soft-constraint) q̈ is
  printed beside them: its constraints yield by solimp's impedance.
With TREE.urdf (`cargo xtask urdf lenarcic|suh`: the spanning tree, each ball as three
continuous joints x, y, z, and the cut joints as `<loop_closure frame1 frame2 type="point">`
elements): Pinocchio's URDF reader loads the tree, the closures are built here as CONTACT_3D
RigidConstraintModels from the two frames, and at the same poses the closure residuals, the
orientations and the bodies' angular accelerations at rest (world axes) must equal the MJCF's
(CLOSURE_TOL, ORIENT_TOL, DYN_TOL relative): the two files describe one mechanism. URDF has no
armature: the slides' (the drives' reflected inertia) is copied from the MJCF joint by joint.
Korayem: the MJCF's frames dh_frame_1..6, Pinocchio's RNEA and CRBA equal our forward
kinematics, RNEA and CRBA at the reference's random states (check_korayem.py's Pinocchio check,
given the MJCF).
Prints the worst figures and exits non-zero on any failure.
"""

import json
import os
import sys
import time
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pinocchio as pin

CLOSURE_TOL = 1e-9
ORIENT_TOL = 1e-9
# Relative: the KKT system mixes the legs' 1e-6 kg m² inertias with the slides' 1 kg armature,
# and its least-squares solution loses six or seven of the sixteen digits on Lenarčič's model.
DYN_TOL = 1e-8
ACC_TOL = 1e-9
MASS_TOL = 1e-12
DYN_POSES = 20


def pin_q(model, qpos):
    """Pinocchio's configuration from joint values by name (balls [w, x, y, z] -> [x, y, z, w])."""
    q = pin.neutral(model)
    seen = set()
    for name, v in qpos.items():
        j = model.getJointId(name)
        if j >= model.njoints:
            raise SystemExit(f"FAIL: Pinocchio has no joint {name}")
        a = model.idx_qs[j]
        q[a : a + len(v)] = [v[1], v[2], v[3], v[0]] if len(v) == 4 else v
        seen.add(j)
    missing = [model.names[j] for j in range(1, model.njoints) if j not in seen]
    if missing:
        raise SystemExit(f"FAIL: joints unset: {missing}")
    return q


def rotation_angle(r):
    c = (np.trace(r) - 1.0) / 2.0
    s = 0.5 * np.linalg.norm([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return float(np.arctan2(s, c))


def quat_matrix(q):
    r = np.empty(9)
    mujoco.mju_quat2Mat(r, np.asarray(q, dtype=float))
    return r.reshape(3, 3)


def dof_map(model, m):
    """Pinocchio's velocity index of every MuJoCo dof (joints matched by name; a ball's three
    dofs are the local angular velocity in both)."""
    out = np.empty(m.nv, dtype=int)
    for j in range(m.njnt):
        pj = model.getJointId(m.joint(j).name)
        n = 3 if m.jnt_type[j] == int(mujoco.mjtJoint.mjJNT_BALL) else 1
        out[m.jnt_dofadr[j] : m.jnt_dofadr[j] + n] = model.idx_vs[pj] + np.arange(n)
    return out


def mujoco_hard_dynamics(m, d, qpos_by_name, perm):
    """q̈ at rest with hard equality constraints, from MuJoCo's M, bias and equality Jacobian
    (in Pinocchio's dof order), MuJoCo's own soft q̈, and M itself."""
    mujoco.mj_resetData(m, d)
    for name, v in qpos_by_name.items():
        a = m.jnt_qposadr[m.joint(name).id]
        d.qpos[a : a + len(v)] = v
    # Position actuators commanded to their current length: no actuator force at rest.
    mujoco.mj_forward(m, d)
    d.ctrl[:] = d.actuator_length
    mujoco.mj_forward(m, d)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, full)
    rows = d.efc_type[: d.nefc] == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
    jac = d.efc_J.reshape(d.nefc, m.nv)[rows] if d.nefc else np.zeros((0, m.nv))
    n, k = m.nv, jac.shape[0]
    kkt = np.block([[full, jac.T], [jac, np.zeros((k, k))]])
    rhs = np.concatenate([-d.qfrc_bias, np.zeros(k)])
    sol = np.linalg.lstsq(kkt, rhs, rcond=1e-14)[0]
    inv = np.empty(n, dtype=int)
    inv[perm] = np.arange(n)
    p = lambda x: x[inv]  # MuJoCo dof order -> Pinocchio's
    return p(sol[:n]), p(d.qacc.copy()), full[np.ix_(inv, inv)]


def static_errors(model, data, q, constraints, pose, frame_body):
    """The largest closure residual (m) and body orientation error against ours (rad) at q."""
    pin.framesForwardKinematics(model, data, q)
    closure = 0.0
    for c in constraints:
        a = data.oMi[c.joint1_id] * c.joint1_placement
        b = data.oMi[c.joint2_id] * c.joint2_placement
        closure = max(closure, float(np.linalg.norm(a.translation - b.translation)))
    base = data.oMf[model.getFrameId(frame_body)].rotation if frame_body else np.eye(3)
    orient = 0.0
    for body, quat in pose["bodies"].items():
        r = data.oMf[model.getFrameId(body)].rotation
        orient = max(orient, rotation_angle(r.T @ base @ quat_matrix(quat)))
    return closure, orient


def closed_loop(path, ref):
    model, constraints = pin.buildModelAndLegacyConstraintsFromMJCF(path)
    data = model.createData()
    m = mujoco.MjModel.from_xml_path(path)
    d = mujoco.MjData(m)
    model.gravity.linear = m.opt.gravity.copy()
    ok = model.nv == m.nv and len(constraints) == m.neq
    print(f"  Pinocchio {pin.__version__}: loaded (nq {model.nq}, nv {model.nv}, {len(constraints)} "
          f"{constraints[0].type if constraints else ''} constraints from {m.neq} equality connect) "
          f"{'ok' if ok else 'FAIL'}")
    if not ok:
        return False
    frame_body = ref.get("frame_body")
    worst_c = worst_o = 0.0
    for pose in ref["static"]:
        c, o = static_errors(model, data, pin_q(model, pose["qpos"]), constraints, pose, frame_body)
        worst_c, worst_o = max(worst_c, c), max(worst_o, o)
    good = worst_c <= CLOSURE_TOL and worst_o <= ORIENT_TOL
    ok &= good
    print(f"  static  ({len(ref['static'])} poses): worst closure residual {worst_c:.3e} m [tol {CLOSURE_TOL:g}], "
          f"worst orientation error {worst_o:.3e} rad {'ok' if good else 'FAIL'}")
    cdatas = [c.createData() for c in constraints]
    pin.initConstraintDynamics(model, data, constraints, cdatas)
    prox = pin.ProximalSettings(1e-14, 1e-12, 50)
    perm = dof_map(model, m)
    worst_dyn = worst_acc = worst_m = worst_soft = 0.0
    poses = ref["static"][:DYN_POSES]
    for pose in poses:
        q = pin_q(model, pose["qpos"])
        v = np.zeros(model.nv)
        qdd = pin.constraintDynamics(model, data, q, v, np.zeros(model.nv), constraints, cdatas, prox)
        jac = pin.getConstraintsJacobian(model, data, constraints, cdatas)
        hard, soft, full = mujoco_hard_dynamics(m, d, pose["qpos"], perm)
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        scale = max(float(np.max(np.abs(hard))), 1e-300)
        worst_dyn = max(worst_dyn, float(np.max(np.abs(qdd - hard))) / scale)
        worst_soft = max(worst_soft, float(np.max(np.abs(soft - hard))) / scale)
        worst_acc = max(worst_acc, float(np.max(np.abs(jac @ qdd))))
        worst_m = max(worst_m, float(np.max(np.abs(mass - full))))
    good = worst_dyn <= DYN_TOL and worst_acc <= ACC_TOL and worst_m <= MASS_TOL
    ok &= good
    print(f"  dynamics at rest ({len(poses)} poses, gravity): |q̈_Pinocchio - q̈_KKT(MuJoCo)| / |q̈| worst "
          f"{worst_dyn:.3e} [tol {DYN_TOL:g}], |J q̈| {worst_acc:.3e} [tol {ACC_TOL:g}], |M_pin - M_mj| "
          f"{worst_m:.3e} [tol {MASS_TOL:g}]; MuJoCo's soft q̈ differs by {worst_soft:.3e} "
          f"{'ok' if good else 'FAIL'}")
    return ok


def ball_angles(quat):
    """(a, b, c) with R(quat) = Rx(a) Ry(b) Rz(c): the three joints of a ball in the URDF."""
    r = quat_matrix(quat)
    return [np.arctan2(-r[1, 2], r[2, 2]), np.arcsin(np.clip(r[0, 2], -1, 1)), np.arctan2(-r[0, 1], r[0, 0])]


def urdf_q(model, qpos):
    """The URDF model's configuration: balls as three angles; continuous joints as (cos, sin)."""
    values = {}
    for name, v in qpos.items():
        if len(v) == 4:
            for axis, x in zip("xyz", ball_angles(v)):
                values[f"{name}_{axis}"] = x
        else:
            values[name] = v[0]
    q = pin.neutral(model)
    for j in range(1, model.njoints):
        x = values[model.names[j]]
        a = model.idx_qs[j]
        q[a : a + model.nqs[j]] = [np.cos(x), np.sin(x)] if model.nqs[j] == 2 else [x]
    return q


def urdf_tree(path, ref, mjcf_path):
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    m_mj, c_mj = pin.buildModelAndLegacyConstraintsFromMJCF(mjcf_path)
    d_mj = m_mj.createData()
    model.gravity.linear = mujoco.MjModel.from_xml_path(mjcf_path).opt.gravity.copy()
    m_mj.gravity.linear = model.gravity.linear.copy()
    # URDF has no armature (the drives' reflected inertia): the MJCF's, joint by joint.
    for j in range(1, m_mj.njoints):
        if m_mj.nvs[j] == 1 and model.existJointName(m_mj.names[j]):
            model.armature[model.idx_vs[model.getJointId(m_mj.names[j])]] = m_mj.armature[m_mj.idx_vs[j]]
    constraints = pin.StdVec_RigidConstraintModel()
    for e in ET.parse(path).getroot().iter("loop_closure"):
        f1, f2 = (model.frames[model.getFrameId(e.get(k))] for k in ("frame1", "frame2"))
        constraints.append(pin.RigidConstraintModel(
            pin.ContactType.CONTACT_3D, model, f1.parentJoint, f1.placement, f2.parentJoint, f2.placement))
    ok = len(constraints) == len(c_mj)
    frame_body = ref.get("frame_body")
    worst_c = worst_o = worst_a = 0.0
    cd, cd_mj = [c.createData() for c in constraints], [c.createData() for c in c_mj]
    pin.initConstraintDynamics(model, data, constraints, cd)
    pin.initConstraintDynamics(m_mj, d_mj, c_mj, cd_mj)
    prox = pin.ProximalSettings(1e-14, 1e-12, 50)
    for i, pose in enumerate(ref["static"]):
        q = urdf_q(model, pose["qpos"])
        c, o = static_errors(model, data, q, constraints, pose, frame_body)
        worst_c, worst_o = max(worst_c, c), max(worst_o, o)
        if i >= DYN_POSES:
            continue
        qm = pin_q(m_mj, pose["qpos"])
        acc = []
        for mod, dat, cm, cdat, qq in ((model, data, constraints, cd, q), (m_mj, d_mj, c_mj, cd_mj, qm)):
            v = np.zeros(mod.nv)
            qdd = pin.constraintDynamics(mod, dat, qq, v, np.zeros(mod.nv), cm, cdat, prox)
            pin.forwardKinematics(mod, dat, qq, v, qdd)
            pin.updateFramePlacements(mod, dat)
            acc.append(np.concatenate([
                pin.getFrameAcceleration(mod, dat, mod.getFrameId(b), pin.LOCAL_WORLD_ALIGNED).angular
                for b in pose["bodies"]]))
        worst_a = max(worst_a, float(np.max(np.abs(acc[0] - acc[1]))) / max(float(np.max(np.abs(acc[1]))), 1e-300))
    good = ok and worst_c <= CLOSURE_TOL and worst_o <= ORIENT_TOL and worst_a <= DYN_TOL
    print(f"  URDF tree ({model.nq} q, {len(constraints)} loop_closure as CONTACT_3D): worst closure residual "
          f"{worst_c:.3e} m, worst orientation error {worst_o:.3e} rad, bodies' angular accelerations at rest "
          f"against the MJCF's: worst relative difference {worst_a:.3e} {'ok' if good else 'FAIL'}")
    return good


def korayem(path, ref):
    """Korayem's MJCF in Pinocchio: the URDF check of check_korayem.py on the MJCF (frames, RNEA,
    CRBA against ours)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import check_korayem

    return check_korayem.check_pinocchio(path, ref)


def main():
    path, ref_path = sys.argv[1:3]
    start = time.time()
    with open(ref_path) as f:
        ref = json.load(f)
    print(f"{ref['model']} in Pinocchio: {path}")
    ok = korayem(path, ref) if ref["model"] == "korayem" else closed_loop(path, ref)
    if len(sys.argv) > 3:
        ok &= urdf_tree(sys.argv[3], ref, path)
    print(f"  {time.time() - start:.1f} s")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
