"""NSGA-II (pymoo) over the Lenarčič space of docs/designs/lenarcic-space.toml, each generation
evaluated in one `shoulder_kinematics.evaluate` call (in parallel, in Rust).

    pip install pymoo
    python python/examples/nsga2_lenarcic.py [--generations 10] [--population 24]

The space file gives the parameters and their ranges, the objectives (both maximised here) and
the constraints; invalid designs (the design validation or a metric failing) are penalised.
"""

import argparse
import pathlib

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

import shoulder_kinematics as sk

ROOT = pathlib.Path(__file__).resolve().parents[2]


class LenarcicProblem(Problem):
    def __init__(self, space, resolution):
        self.space, self.resolution = space, resolution
        lo, hi = space.bounds.T
        super().__init__(n_var=len(lo), n_obj=2, n_ieq_constr=2, xl=lo, xu=hi)

    def _evaluate(self, x, out, *args, **kwargs):
        m = sk.evaluate(self.space, x, resolution=self.resolution)
        bad = ~m["valid"]
        # Maximise both (pymoo minimises).
        f = -np.column_stack([m["min_delta_r"], m["min_leg_central_distance"]])
        # The space's constraints: overlap_min >= 0, min_leg_leg_distance >= 0.1 (g <= 0).
        g = np.column_stack([-m["overlap_min"], 0.1 - m["min_leg_leg_distance"]])
        f[bad], g[bad] = 1e3, 1e3
        out["F"], out["G"] = f, g


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--generations", type=int, default=10)
    ap.add_argument("--population", type=int, default=24)
    ap.add_argument("--resolution", default="test", choices=["test", "default", "full"])
    args = ap.parse_args()
    space = sk.Space(ROOT / "docs/designs/lenarcic-space.toml")
    res = minimize(LenarcicProblem(space, args.resolution), NSGA2(pop_size=args.population),
                   ("n_gen", args.generations), seed=1, verbose=False)
    paper = sk.evaluate(space, space.base_parameters[None], resolution=args.resolution)
    print(f"paper design: min_delta_r {paper['min_delta_r'][0]:.4f} h/rad, "
          f"min_leg_central_distance {paper['min_leg_central_distance'][0]:.4f} h")
    print(f"front ({len(res.F)} designs), {', '.join(space.parameters)}:")
    for x, f in sorted(zip(res.X, res.F), key=lambda p: p[1][0]):
        print(f"  {np.array2string(x, precision=4)}  min_delta_r {-f[0]:.4f}  clearance {-f[1]:.4f}")


if __name__ == "__main__":
    main()
