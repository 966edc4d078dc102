"""The general DH chain: agreement with an independent DH computation, finite differences,
the batch forms and the Rust side (the xtask's reference data), to 1e-12."""

import json

import numpy as np
import pytest

import shoulder_kinematics as sk


def dh_standard(a, alpha, d, theta):
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1.0]])


def dh_modified(a, alpha, d, theta):
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1.0]])


def numpy_fk(table, q, modified=False, prismatic=()):
    t = np.eye(4)
    frames = [t]
    for i, (a, alpha, d, theta) in enumerate(table):
        if i in prismatic:
            d = d + q[i]
        else:
            theta = theta + q[i]
        t = t @ (dh_modified if modified else dh_standard)(a, alpha, d, theta)
        frames.append(t)
    return np.array(frames)


TABLE = np.array([[0.1, np.pi / 2, 0.2, 0.0], [0.3, 0.0, 0.0, 0.1], [0.25, -np.pi / 2, 0.05, 0.0], [0.0, 0.4, 0.1, 0.2]])


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_fk_matches_independent_dh(convention, rng):
    chain = sk.Chain.from_dh(TABLE, convention=convention, joints=["revolute", "prismatic", "revolute", "revolute"])
    for _ in range(20):
        q = rng.uniform(-2, 2, 4)
        want = numpy_fk(TABLE, q, modified=convention == "modified", prismatic=(1,))
        np.testing.assert_allclose(chain.fk_all(q), want, atol=1e-12, rtol=0)
        np.testing.assert_allclose(chain.fk(q), want[-1], atol=1e-12, rtol=0)
        buf = np.empty((4, 4))
        assert chain.fk(q, out=buf) is buf and np.array_equal(buf, chain.fk(q))


def test_jacobian_matches_finite_differences(rng):
    chain = sk.Chain.korayem()
    for _ in range(10):
        q = rng.uniform(-1, 1, 6)
        j = chain.jacobian(q)
        h = 1e-6
        for k in range(6):
            dq = np.zeros(6)
            dq[k] = h
            tp, tm = chain.fk(q + dq), chain.fk(q - dq)
            np.testing.assert_allclose(j[:3, k], (tp[:3, 3] - tm[:3, 3]) / (2 * h), atol=1e-8)
            # Angular column: the axial vector of dR R^T / dq.
            w = (tp[:3, :3] - tm[:3, :3]) / (2 * h) @ chain.fk(q)[:3, :3].T
            np.testing.assert_allclose(j[3:, k], [w[2, 1], w[0, 2], w[1, 0]], atol=1e-8)


def test_batches_equal_single_calls_bit_for_bit(rng):
    chain = sk.Chain.korayem()
    q = rng.uniform(-1, 1, (257, 6))
    fk = chain.fk_batch(q)
    jb = chain.jacobian_batch(q)
    pos = chain.position_batch(q)
    assert fk.shape == (257, 4, 4) and jb.shape == (257, 6, 6) and pos.shape == (257, 3)
    for i in range(0, 257, 16):
        assert np.array_equal(fk[i], chain.fk(q[i]))
        assert np.array_equal(jb[i], chain.jacobian(q[i]))
        assert np.array_equal(pos[i], fk[i, :3, 3])


def test_ik_round_trips():
    chain = sk.Chain.korayem()
    lim = chain.limits
    rng = np.random.default_rng(1)
    q = lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.uniform(0.1, 0.9, (8, 6))
    targets = chain.position_batch(q)
    sol, res = chain.ik_batch(targets)
    assert sol.shape == (8, 6) and res.shape == (8,)
    np.testing.assert_allclose(chain.position_batch(sol), targets, atol=1e-10)
    assert np.all((sol >= lim[:, 0] - 1e-12) & (sol <= lim[:, 1] + 1e-12))
    one, r = chain.ik_position(targets[0])
    np.testing.assert_allclose(chain.fk(one)[:3, 3], targets[0], atol=1e-10)
    pose_q, ep, er = chain.ik(chain.fk(q[0]), seed=q[0] + 0.05)
    assert ep < 1e-9 and er < 1e-9
    np.testing.assert_allclose(chain.fk(pose_q), chain.fk(q[0]), atol=1e-9)


def test_chain_from_joints_and_file_agree(tmp_path):
    joints = [
        {"convention": "standard", "joint": "revolute", "a_m": 0.3, "alpha_deg": 0.0, "d_m": 0.0, "range_deg": [-90, 90]},
        {"convention": "standard", "joint": "revolute", "a_m": 0.2, "alpha_deg": 90.0, "d_m": 0.1},
    ]
    a = sk.Chain.from_joints(joints, name="two")
    path = tmp_path / "two.json"
    path.write_text(json.dumps({"name": "two", "joints": joints}))
    b = sk.Chain.from_file(path)
    c = sk.Chain.from_dh([[0.3, 0, 0, 0], [0.2, np.pi / 2, 0.1, 0]], limits=[[-np.pi / 2, np.pi / 2], [-np.inf, np.inf]])
    q = np.array([0.3, -0.7])
    assert np.array_equal(a.fk(q), b.fk(q))
    np.testing.assert_allclose(a.fk(q), c.fk(q), atol=1e-15)
    np.testing.assert_allclose(a.limits, c.limits, atol=1e-15)


def test_workspace_volume_of_a_planar_arm():
    # Two links of 0.3 m, full turns: the end point covers a disc (a flat voxel layer);
    # the volume is positive, bounded by the disc's bounding layer, and grows with the closure.
    chain = sk.Chain.from_dh([[0.3, 0, 0, 0], [0.3, 0, 0, 0]], limits=[[-np.pi, np.pi]] * 2)
    v, torso = chain.workspace_volume(samples=20000, voxel_m=0.05)
    assert torso is None
    assert 0 < v <= (1.3 * 1.3) * 0.05 * 2
    korayem = sk.Chain.korayem()
    free, clear = korayem.workspace_volume(
        samples=2000, voxel_m=0.1,
        torso=json.dumps({"centre_x_m": -0.025, "centre_y_m": -0.12, "semi_axis_x_m": 0.15,
                          "semi_axis_y_m": 0.1, "z_min_m": -0.1, "z_max_m": 0.6}))
    assert 0 < clear <= free


def test_agrees_with_the_rust_cli_reference(xtask, tmp_path):
    """The xtask's Korayem reference states (our RNEA, CRBA and DH frames, computed by the Rust
    library directly) against the bindings."""
    out = tmp_path / "k.xml"
    xtask("mjcf", "korayem", "--out", out, "--poses", 20)
    ref = json.loads(out.with_suffix(".json").read_text())
    chain, dyn = sk.Chain.korayem(), sk.korayem_dynamics()
    assert np.allclose(dyn.gravity, ref["gravity_base"], atol=0, rtol=0)
    for s in ref["states"]:
        q, qd, qdd = (np.asarray(s[k]) for k in ("q", "qd", "qdd"))
        np.testing.assert_allclose(dyn.rnea(q, qd, qdd), s["tau"], atol=1e-12, rtol=0)
        np.testing.assert_allclose(dyn.crba(q), s["mass_matrix"], atol=1e-12, rtol=0)
        frames = chain.fk_all(q)
        for k, f in enumerate(s["dh_frames"], start=1):
            np.testing.assert_allclose(frames[k][:3, 3], f["pos"], atol=1e-12, rtol=0)
    assert sk.korayem_urdf() == xtask("urdf", "korayem")
    assert sk.korayem_mjcf() == out.read_text()


def test_dynamics_batches_and_custom_links(rng):
    chain = sk.Chain.from_dh([[0.3, 0, 0, 0], [0.2, 0, 0, 0]])
    links = [{"mass": 1.0, "com": [-0.15, 0, 0], "inertia": np.diag([1e-4, 7.5e-3, 7.5e-3])},
             {"mass": 0.5, "com": [-0.1, 0, 0], "inertia": np.diag([1e-4, 1.7e-3, 1.7e-3])}]
    dyn = sk.dynamics(chain, links, gravity=[0, -9.81, 0])
    q, qd, qdd = rng.uniform(-1, 1, (3, 50, 2))
    tau = dyn.rnea_batch(q, qd, qdd)
    h = dyn.crba_batch(q)
    for i in range(0, 50, 7):
        assert np.array_equal(tau[i], dyn.rnea(q[i], qd[i], qdd[i]))
        assert np.array_equal(h[i], dyn.crba(q[i]))
        # RNEA at zero gravity and velocity is H qdd.
    flat = sk.dynamics(chain, links, gravity=[0, 0, 0])
    for i in range(5):
        np.testing.assert_allclose(flat.rnea(q[i], np.zeros(2), qdd[i]), flat.crba(q[i]) @ qdd[i], atol=1e-12)
    assert "<robot name=\"chain\">" in chain.to_urdf(dyn)
