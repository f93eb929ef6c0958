#!/usr/bin/python3
"""The figure of BENCHMARKS.md "Kinks": the largest gap to a Monte Carlo (in
its standard errors, over every quantity, instant, mean and variance) against
the closed loops spent, one line per family of gPC runs.

usage: bench/gap_vs_loops.py MC_FOLDER OUT.png FAMILY=FOLDER[,FOLDER...] ...
(bench/gap_to_mc.py's rules; matplotlib from Debian's python3-matplotlib)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gap_to_mc import gap  # noqa: E402


def main():
    mc_folder, out, families = sys.argv[1], sys.argv[2], sys.argv[3:]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for family in families:
        label, folders = family.rsplit("=", 1)
        points = []
        for folder in folders.split(","):
            r = gap(mc_folder, folder)
            points.append((r["loops"], max(r["best"]["mean"][0], r["best"]["var"][0])))
        points.sort()
        ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=label)
    ax.axhline(2.0, color="grey", linestyle="--", linewidth=0.8, label="2 s.e. (target)")
    ax.axvline(50, color="grey", linestyle=":", linewidth=0.8, label="50 closed loops (target)")
    ax.set_xlabel("closed loops")
    ax.set_ylabel("largest |gPC - MC| / MC s.e. (mean or variance)")
    ax.set_yscale("log")
    ax.set_title("CSTR: gap to the 30,000-sample Monte Carlo")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
