"""Errors and hostile input: every library error is a Python exception with the library's
message (ValueError where the input is at fault); arrays of any layout and dtype that numpy
can read as float64 work; a panic becomes an InternalError; the GIL is released in batches."""

import threading
import time

import numpy as np
import pytest

import shoulder_kinematics as sk


@pytest.fixture(scope="module")
def chain():
    return sk.Chain.korayem()


def test_nan_and_out_of_range_are_input_errors(chain):
    with pytest.raises(sk.InputError, match="joint value"):
        chain.fk([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError):
        chain.jacobian([np.inf] * 6)
    with pytest.raises(sk.InputError, match="row 3"):
        q = np.zeros((5, 6))
        q[3, 1] = np.nan
        chain.fk_batch(q)
    with pytest.raises(sk.InputError):
        sk.ParallelShoulder().inverse([0.0, np.nan, 0.0])
    with pytest.raises(sk.InputError, match="d_over_h"):
        sk.ParallelShoulder({"d_over_h": 1.5})
    with pytest.raises(sk.InputError, match="no_such_field"):
        sk.ParallelShoulder({"no_such_field": 1.0})


def test_wrong_shapes_and_dtypes(chain):
    with pytest.raises(sk.InputError, match="expected 6 joint values"):
        chain.fk(np.zeros(5))
    with pytest.raises(sk.InputError, match=r"expected shape \(M, 6\)"):
        chain.fk_batch(np.zeros((4, 5)))
    with pytest.raises((TypeError, ValueError)):
        chain.fk_batch(np.zeros((2, 3, 6)))
    with pytest.raises((TypeError, ValueError)):
        chain.fk(np.array(["a"] * 6))
    with pytest.raises((TypeError, ValueError)):
        chain.fk(None)
    with pytest.raises(sk.InputError, match="4x4"):
        chain.ik(np.eye(3))
    with pytest.raises(sk.InputError):
        sk.Chain.from_dh(np.zeros((9, 4)))
    with pytest.raises(sk.InputError):
        sk.Chain.from_dh(np.zeros((2, 4)), convention="craig")
    with pytest.raises(sk.InputError):
        sk.evaluate("no-such-mechanism", [{}])


def test_layouts_and_dtypes_that_numpy_reads(chain):
    rng = np.random.default_rng(3)
    q = rng.uniform(-1, 1, (40, 6))
    want = chain.fk_batch(q)
    assert np.array_equal(chain.fk_batch(np.asfortranarray(q)), want)
    wide = np.zeros((40, 12))
    wide[:, ::2] = q
    assert np.array_equal(chain.fk_batch(wide[:, ::2]), want)
    assert np.array_equal(chain.fk_batch(q[::-1])[::-1], want)
    assert np.array_equal(chain.fk_batch(q.astype(np.float32)), chain.fk_batch(q.astype(np.float32).astype(float)))
    assert np.array_equal(chain.fk(np.zeros(6, dtype=np.int64)), chain.fk([0.0] * 6))
    assert np.array_equal(chain.fk(list(q[0])), want[0])


def test_empty_batches_give_empty_results(chain):
    assert chain.fk_batch(np.zeros((0, 6))).shape == (0, 4, 4)
    assert chain.jacobian_batch(np.zeros((0, 6))).shape == (0, 6, 6)
    q, r = chain.ik_batch(np.zeros((0, 3)))
    assert q.shape == (0, 6) and r.shape == (0,)
    out = sk.evaluate("lenarcic", [], resolution="test", groups=["survey"])
    assert out["valid"].shape == (0,)


def test_unreachable_target(chain):
    with pytest.raises(sk.UnreachableError, match="no inverse-kinematics solution"):
        chain.ik_position([5.0, 0.0, 0.0])
    with pytest.raises(ValueError):
        chain.ik_batch(np.array([[0.2, 0.1, 0.4], [5.0, 0.0, 0.0]]))


def test_messages_are_the_librarys(xtask, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("d_over_h = 1.5\n")
    try:
        xtask("mjcf", "lenarcic", "--design", bad, "--out", tmp_path / "x.xml")
    except Exception as e:  # noqa: BLE001 - the CLI fails with the library's message
        cli = e.stderr
    with pytest.raises(sk.InputError) as info:
        sk.ParallelShoulder(bad)
    assert str(info.value) in cli


@pytest.mark.parametrize("worker", [False, True])
def test_a_panic_becomes_an_exception(worker):
    with pytest.raises(sk.InternalError, match="test panic"):
        sk._native._panic_for_test(worker)
    assert issubclass(sk.InternalError, RuntimeError)
    # The interpreter and the library still work afterwards.
    assert sk.Chain.korayem().fk(np.zeros(6)).shape == (4, 4)


def test_gil_is_released_during_a_long_batch():
    chain = sk.Chain.korayem()
    lim = chain.limits
    rng = np.random.default_rng(5)
    base = lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.uniform(0.1, 0.9, (3000, 6))
    # Long enough to tell on an idle machine too (3000 targets took under 50 ms there).
    targets = np.tile(chain.position_batch(base), (20, 1))
    ticks = []
    running = threading.Event()
    stop = threading.Event()

    def counter():
        running.set()
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=counter)
    t.start()
    running.wait()
    start = time.perf_counter()
    chain.ik_batch(targets)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    assert end - start > 0.05, "the batch is too short to tell"
    assert len(during) >= 5, f"the other thread ran {len(during)} times during a {end - start:.3f} s batch"
