"""Speed of the bindings (issue 27, item 5): a benchmark, not a test.

* single forward kinematics from Python: `Chain.fk` against `pin.forwardKinematics` on
  Korayem's arm (the same URDF), both called from Python in the same run;
* batch forward kinematics of 10^6 poses from numpy (`Chain.fk_batch`: the copy in, the kernel
  on rayon, the (N, 4, 4) array out) against the Rust kernel alone on the same poses
  (`Chain._rust_fk_batch_seconds`: the same kernel, no numpy).

Run: python python/benchmarks/bench.py [--poses N] (prints one line per figure). Every timing
is the best of several repeats; the machine should be quiet.
"""

import argparse
import os
import sys
import tempfile
import timeit

import numpy as np

import shoulder_kinematics as sk


def best(fn, number, repeat):
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--poses", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    chain = sk.Chain.korayem()
    rng = np.random.default_rng(0)
    lim = chain.limits
    q1 = lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.uniform(0, 1, 6)

    ours = best(lambda: chain.fk(q1), 20_000, args.repeat)
    print(f"single FK, shoulder_kinematics Chain.fk:       {ours * 1e9:8.0f} ns/call (a new (4, 4) array)")
    buf = np.empty((4, 4))
    ours = best(lambda: chain.fk(q1, out=buf), 20_000, args.repeat)
    print(f"single FK, Chain.fk(q, out=buf):               {ours * 1e9:8.0f} ns/call (in place, as pin)")
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
        print("single FK, pin.forwardKinematics:              (pinocchio not installed)")
    if pin is not None:
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "korayem.urdf")
            with open(path, "w") as f:
                f.write(sk.korayem_urdf())
            model = pin.buildModelFromUrdf(path)
        data = model.createData()
        theirs = best(lambda: pin.forwardKinematics(model, data, q1), 20_000, args.repeat)
        print(f"single FK, pin.forwardKinematics:              {theirs * 1e9:8.0f} ns/call  "
              f"(ours / pin = {ours / theirs:.2f})")

    q = lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.uniform(0, 1, (args.poses, 6))
    chain.fk_batch(q[:1000])
    py_batch = best(lambda: chain.fk_batch(q), 1, max(3, args.repeat // 2))
    rust = min(chain._rust_fk_batch_seconds(q) for _ in range(max(3, args.repeat // 2)))
    n = args.poses
    print(f"batch FK of {n} poses from numpy (fk_batch):  {n / py_batch / 1e6:8.2f} M poses/s ({py_batch * 1e3:.1f} ms)")
    print(f"batch FK, the Rust kernel alone:               {n / rust / 1e6:8.2f} M poses/s ({rust * 1e3:.1f} ms)")
    print(f"numpy batch / Rust batch throughput:           {rust / py_batch:8.2f}  (goal >= 0.8)")
    print(f"threads: {os.cpu_count()} logical CPUs; python {sys.version.split()[0]}; numpy {np.__version__}")


if __name__ == "__main__":
    main()
