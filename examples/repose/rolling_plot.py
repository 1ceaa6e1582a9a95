#!/usr/bin/env python3
"""Angle of repose versus rolling friction, from rolling_sweep.dat (rolling_sweep.sh).

    python3 rolling_plot.py rolling_sweep.dat rolling.png

Each pour is a dot, the mean per mu_roll a line; the dashed line is the repose example's
rounded cubes (n = 8) without rolling resistance, for comparison.
"""
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    runs = defaultdict(list)
    with open(argv[1]) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            mu, _seed, angle = line.split()
            runs[float(mu)].append(float(angle))
    mus = sorted(runs)
    means = [sum(runs[m]) / len(runs[m]) for m in mus]
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    for m in mus:
        ax.plot([m] * len(runs[m]), runs[m], "o", color="tab:blue", alpha=0.6)
    ax.plot(mus, means, "-", color="tab:blue", label="spheres (n = 2), mean of the pours")
    ax.axhline(27.9, color="tab:gray", ls="--", label="rounded cubes (n = 8), no rolling model")
    ax.set_xlabel("rolling friction mu_roll (rolling sds, torque mu_roll F_n R_eff)")
    ax.set_ylabel("angle of repose (degrees)")
    ax.set_title("in.repose: rolling resistance raises the heap")
    ax.set_ylim(bottom=0)
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(argv[2])
    print(f"wrote {argv[2]}")


if __name__ == "__main__":
    main(sys.argv)
