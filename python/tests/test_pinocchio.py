"""Korayem's chain against Pinocchio (pin, pinned in CI) through our URDF: forward kinematics,
the Jacobian, RNEA and CRBA to 1e-9."""

import numpy as np
import pytest

import shoulder_kinematics as sk

pin = pytest.importorskip("pinocchio")

TOL = 1e-9
# The URDF's world link is turned by pi about x (Korayem's base z points down).
WORLD = np.diag([1.0, -1.0, -1.0])


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    path = tmp_path_factory.mktemp("urdf") / "korayem.urdf"
    path.write_text(sk.korayem_urdf())
    m = pin.buildModelFromUrdf(str(path))
    m.gravity.linear = WORLD @ np.asarray(sk.korayem_dynamics().gravity)
    return m


def states(n=25):
    rng = np.random.default_rng(7)
    lim = sk.Chain.korayem().limits
    q = lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.uniform(0, 1, (n, 6))
    return q, rng.uniform(-2, 2, (n, 6)), rng.uniform(-2, 2, (n, 6))


def test_fk_and_jacobian(model):
    data = model.createData()
    chain = sk.Chain.korayem()
    fid = [model.getFrameId(f"dh_frame_{k}") for k in range(1, 7)]
    q, _, _ = states()
    for qi in q:
        pin.computeJointJacobians(model, data, qi)
        pin.framesForwardKinematics(model, data, qi)
        frames = chain.fk_all(qi)
        for k, f in enumerate(fid, start=1):
            o = data.oMf[f]
            np.testing.assert_allclose(o.translation, WORLD @ frames[k][:3, 3], atol=TOL, rtol=0)
            np.testing.assert_allclose(o.rotation, WORLD @ frames[k][:3, :3], atol=TOL, rtol=0)
        j = pin.getFrameJacobian(model, data, fid[-1], pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        ours = chain.jacobian(qi)
        np.testing.assert_allclose(j[:3], WORLD @ ours[:3], atol=TOL, rtol=0)
        np.testing.assert_allclose(j[3:], WORLD @ ours[3:], atol=TOL, rtol=0)


def test_rnea_and_crba(model):
    data = model.createData()
    dyn = sk.korayem_dynamics()
    q, qd, qdd = states()
    tau = dyn.rnea_batch(q, qd, qdd)
    h = dyn.crba_batch(q)
    for i in range(len(q)):
        np.testing.assert_allclose(pin.rnea(model, data, q[i], qd[i], qdd[i]), tau[i], atol=TOL, rtol=0)
        m = pin.crba(model, data, q[i])
        m = np.triu(m) + np.triu(m, 1).T
        np.testing.assert_allclose(m, h[i], atol=TOL, rtol=0)
