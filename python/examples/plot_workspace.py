"""The reachable wrist points of Korayem's arm (10^5 random configurations within the joint
ranges, one `fk_batch` call), plotted with matplotlib: a 3-D scatter and the plan view.

    pip install matplotlib
    python python/examples/plot_workspace.py [--out workspace.png]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import shoulder_kinematics as sk  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--out", default="workspace.png")
    args = ap.parse_args()
    arm = sk.Chain.korayem()
    lim = arm.limits
    q = lim[:, 0] + (lim[:, 1] - lim[:, 0]) * np.random.default_rng(0).uniform(0, 1, (args.samples, 6))
    p = arm.position_batch(q)
    volume, _ = arm.workspace_volume(samples=20_000, voxel_m=0.04)
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=1.0, alpha=0.5, c=p[:, 2], cmap="viridis")
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m, down)", title="wrist points, Korayem's arm")
    ax.invert_zaxis()
    top = fig.add_subplot(1, 2, 2)
    top.scatter(p[:, 0], p[:, 1], s=0.2, alpha=0.1)
    top.set(xlabel="x (m)", ylabel="y (m)", aspect="equal",
            title=f"plan view ({args.samples} samples; 4 cm voxels: {volume:.3f} m³)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
