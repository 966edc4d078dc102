"""The two closed-loop mechanisms: inverse against direct kinematics, Jacobians against finite
differences, design loading, scene data, and the exports against the CLI's."""

import json

import numpy as np
import pytest

import shoulder_kinematics as sk

POSES = np.array([[0.1, -0.05, -0.9], [0.2, 0.1, -1.2], [-0.15, 0.05, -0.6], [0.0, 0.25, -1.0]])


def test_parallel_shoulder_inverse_direct_round_trip():
    s = sk.ParallelShoulder()
    for a in POSES:
        lengths = s.inverse(a)
        sols = s.direct(lengths)
        assert any(np.allclose(x["angles"], a, atol=1e-10) for x in sols)
        r = sk.ParallelShoulder.rotation(a)
        assert any(np.abs(x["rotation"] - r).max() < 1e-10 for x in sols)
    batch = s.inverse_batch(POSES)
    for i, a in enumerate(POSES):
        assert np.array_equal(batch[i], s.inverse(a))


@pytest.mark.parametrize("form", ["fixed", "control_law"])
def test_parallel_shoulder_jacobian_matches_finite_differences(form):
    s = sk.ParallelShoulder()
    h = 1e-6
    for a in POSES:
        j = s.jacobian(a, form)
        for k in range(3):
            d = np.zeros(3)
            d[k] = h
            if form == "control_law":
                num = (s.inverse(a + d)[1:] - s.inverse(a - d)[1:]) / (2 * h)
            else:
                # l0 held: the outer lengths |l0 e_z + R p_i - b_i| at the pose's l0.
                g = s.geometry
                l0 = s.inverse(a)[0]

                def outer(x):
                    r = sk.ParallelShoulder.rotation(x)
                    return np.linalg.norm(np.array([0, 0, l0]) + g["platform_points"] @ r.T - g["base_points"], axis=1)

                num = (outer(a + d) - outer(a - d)) / (2 * h)
            np.testing.assert_allclose(j[:, k], num, atol=1e-8)
        assert np.array_equal(s.jacobian_batch(a[None], form)[0], j)


def test_parallel_shoulder_designs_from_dict_file_and_default(tmp_path):
    default = sk.ParallelShoulder()
    assert default.design == sk.paper_design("lenarcic")
    d = dict(default.design, phi_r0_rad=-0.8)
    path = tmp_path / "d.json"
    path.write_text(json.dumps({"phi_r0_rad": -0.8}))
    a, b = sk.ParallelShoulder(d), sk.ParallelShoulder(path)
    assert a.geometry["phi_r0"] == b.geometry["phi_r0"] == -0.8
    toml = tmp_path / "d.toml"
    toml.write_text("phi_r0_rad = -0.8\n")
    assert sk.ParallelShoulder(str(toml)).design == a.design
    phys = sk.ParallelShoulder.physical_model()
    np.testing.assert_allclose(phys.inverse(POSES[0]), 0.17 * default.inverse(POSES[0]), rtol=1e-14)


def test_parallel_shoulder_scene():
    s = sk.ParallelShoulder()
    sc = s.scene(POSES[0])
    seg = sc["segments"]
    assert seg.shape == (4, 2, 3)
    np.testing.assert_allclose(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1), sc["lengths"], atol=1e-14)


def test_parallel_shoulder_mjcf_and_reference_equal_the_clis(xtask, tmp_path):
    out = tmp_path / "l.xml"
    xtask("mjcf", "lenarcic", "--out", out, "--poses", 10)
    assert sk.ParallelShoulder().to_mjcf() == out.read_text()
    ref = json.loads(out.with_suffix(".json").read_text())
    phys = sk.ParallelShoulder.physical_model()
    for p in ref["static"]:
        c = p["ctrl"]
        np.testing.assert_allclose(phys.inverse(p["angles"]), [c["l0"], c["l1"], c["l2"], c["l3"]], atol=1e-12, rtol=0)


def test_actuated_arm_forward_inverse_round_trip():
    arm = sk.ActuatedArm()
    # The inputs of the paper's Fig. 12 (actuated_arm::figures::FIG12_INPUTS).
    x = np.array([260.0, 260.0, 260.0, 310.0, np.pi / 2, 200.0])
    poses = arm.forward_all(x)
    assert len(poses) >= 2  # two shoulder assemblies (Fig. 8's +-psi)
    for p in poses:
        np.testing.assert_allclose(p["inputs"], x, atol=1e-9)
        np.testing.assert_allclose(arm.actuators_of(p["shoulder"], p["theta"]), x, atol=1e-9)
        np.testing.assert_allclose(arm.tool(p["shoulder"], p["theta"]), p["tool"], atol=1e-9)
        assert np.array_equal(arm.frames(p["shoulder"], p["theta"])[-1], arm.tool(p["shoulder"], p["theta"]))
    back = arm.inverse(poses[0]["tool"])
    assert any(np.allclose(b["inputs"], x, atol=1e-7) for b in back)


def test_actuated_arm_shoulder_jacobian_matches_finite_differences():
    arm = sk.ActuatedArm()
    r = sk.ParallelShoulder.rotation([0.2, -0.1, 0.6])
    j = arm.shoulder_jacobian(r)
    theta = np.zeros(3)
    h = 1e-6

    def lengths(rr):
        legs = arm.shoulder_legs(rr)
        return np.linalg.norm(legs["vectors"], axis=1)

    for k in range(3):
        w = np.zeros(3)
        w[k] = h
        def turn(v):
            a = np.linalg.norm(v)
            kx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]]) / a
            return np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * kx @ kx
        num = (lengths(turn(w) @ r) - lengths(turn(-w) @ r)) / (2 * h)
        np.testing.assert_allclose(j[:, k], num, atol=1e-6)
    assert theta.shape == (3,)


def test_actuated_arm_mjcf_equals_the_clis(xtask, tmp_path):
    out = tmp_path / "s.xml"
    xtask("mjcf", "suh", "--out", out)
    assert sk.ActuatedArm().to_mjcf() == out.read_text()


def test_mechanism_lookup_by_alias():
    assert isinstance(sk.mechanism("lenarcic"), sk.ParallelShoulder)
    assert isinstance(sk.mechanism("suh"), sk.ActuatedArm)
    assert sk.mechanism("korayem").dof == 6
    assert sk.mechanisms() == ["parallel-shoulder", "serial-arm-dh", "actuated-arm"]
