"""Batch design evaluation: `evaluate` over dicts and over a space's parameter array, against
the mechanisms' own metrics and the CLI's `explore` output."""

import numpy as np
import pytest

import shoulder_kinematics as sk


def test_evaluate_dicts_equals_the_design_metrics():
    designs = [{}, {"phi_r0_rad": -0.8}, {"d_over_h": 1.5}, {"r_b_over_h": 0.55, "r_p_over_h": 0.3}]
    out = sk.evaluate("lenarcic", designs, resolution="test", groups=["survey", "conditioning"])
    assert list(out["valid"]) == [True, True, False, True]
    assert "d_over_h" in out["error"][2] and out["error"][0] == ""
    assert np.isnan(out["min_delta_r"][2])
    for i in (0, 1, 3):
        design = dict(sk.paper_design("lenarcic"), **designs[i])
        m = sk.ParallelShoulder(design).metrics("test", ["survey", "conditioning"])
        for k, v in m.items():
            assert out[k][i] == v, k
    names = {m["name"] for m in sk.metric_specs("parallel-shoulder") if m["group"] in ("survey", "conditioning")}
    assert names <= set(out)


def test_evaluate_rejects_unknown_fields_per_design():
    out = sk.evaluate("suh", [{"no_such": 1}], resolution="test", groups=["joints"])
    assert not out["valid"][0] and "no_such" in out["error"][0]


@pytest.fixture(scope="module")
def small_space(tmp_path_factory, root):
    text = (root / "docs/designs/lenarcic-space.toml").read_text()
    text = text.replace("designs = 512", "designs = 8").replace('resolution = "default"', 'resolution = "test"')
    text = text.replace("designs = 2\niterations = 40", "designs = 1\niterations = 4")
    path = tmp_path_factory.mktemp("space") / "small.toml"
    path.write_text(text)
    return path


def test_space_array_evaluation(small_space):
    space = sk.Space(small_space)
    assert space.mechanism == "parallel-shoulder"
    assert space.parameters == ["phi_r0_rad", "r_b_over_h", "r_p_over_h"]
    lo, hi = space.bounds.T
    x = np.vstack([space.base_parameters, lo + 0.5 * (hi - lo), lo + 0.9 * (hi - lo)])
    out = sk.evaluate(space, x)
    assert set(space.metrics) <= set(out)
    assert out["feasible"].dtype == bool and out["valid"].all()
    paper = sk.ParallelShoulder().metrics("test")
    for k in space.metrics:
        assert out[k][0] == paper[k], k
    with pytest.raises(sk.InputError, match=r"\(M, 3\)"):
        sk.evaluate(space, np.zeros((2, 2)))


def test_space_run_equals_the_cli(small_space, xtask, tmp_path):
    result = sk.run_space(small_space)
    out = tmp_path / "cli"
    xtask("explore", small_space, "--out", out)
    assert result["designs_csv"] == (out / "designs.csv").read_text()
    assert result["pareto_csv"] == (out / "pareto.csv").read_text()
    assert result["summary"]["mechanism"] == "parallel-shoulder"
