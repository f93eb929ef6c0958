#!/usr/bin/python3
"""The figure of BENCHMARKS.md "Many uncertain parameters": per scenario, the
largest gap to its Monte Carlo reference (in the reference's standard
errors, over every quantity and instant above the resolution, mean or
variance; bench/judge_moments.py's rules) against the closed loops spent,
one line per method.

usage: bench/many_parameters_figure.py OUT.png @SCENARIO=REFERENCE METHOD=FOLDER[,FOLDER...] ... [@SCENARIO=REFERENCE ...]
(each @SCENARIO=REFERENCE starts a panel; matplotlib from Debian's python3-matplotlib)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from judge_moments import measure  # noqa: E402


def loops(folder):
    return json.load(open(f"{folder}/summary.json"))["samples"]


def panels(arguments):
    out = []
    for argument in arguments:
        name, value = argument.split("=", 1)
        if name.startswith("@"):
            out.append({"scenario": name[1:], "reference": value, "methods": []})
        elif out:
            out[-1]["methods"].append((name, value.split(",")))
        else:
            sys.exit(f"many_parameters_figure: {argument}: expected @SCENARIO=REFERENCE first")
    return out


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    found = panels(sys.argv[2:])
    fig, axes = plt.subplots(1, len(found), figsize=(5.2 * len(found), 4.0), squeeze=False)
    for ax, panel in zip(axes[0], found):
        for method, folders in panel["methods"]:
            points = []
            for folder in folders:
                m = measure(panel["reference"], folder)
                points.append((loops(folder), max(m["mean"]["worst"], m["var"]["worst"])))
            points.sort()
            ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=method)
        ax.axhline(3.0, color="grey", linestyle="--", linewidth=0.8, label="3 s.e.")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("closed loops")
        ax.set_ylabel("largest |study - MC| / MC s.e.")
        ax.set_title(f"{panel['scenario']}: gap to 30,000-sample MC")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=110)


if __name__ == "__main__":
    main()
