#!/usr/bin/env python3
"""Whether a surrogate's Sobol indices lie inside a Monte Carlo Sobol
study's intervals (`hps run --method mc --sobol`).

For every (instant, quantity, parameter) where both have an index, it
counts the surrogate's index inside [low - slack, high + slack] of the Monte
Carlo interval, for all instants and for those where the quantity's
standard deviation (the Monte Carlo study's) is at least a share of its
largest over time. The slack (an absolute index, 0.01 by default) lets an
index both estimate as zero (1e-18 against 1e-8) count as agreeing.

usage: bench/judge_sobol.py MC_SOBOL_FOLDER SURROGATE_FOLDER [SLACK]
"""
import csv
import sys


def rows(folder, name):
    with open(f"{folder}/{name}") as f:
        return list(csv.DictReader(f))


def main():
    mc_folder, surrogate_folder = sys.argv[1], sys.argv[2]
    slack = float(sys.argv[3]) if len(sys.argv) > 3 else 0.01
    std = {(r["time"], r["quantity"]): float(r["std"]) for r in rows(mc_folder, "moments.csv")}
    peak = {}
    for (t, q), s in std.items():
        peak[q] = max(peak.get(q, 0.0), s)
    surrogate = {(r["time"], r["quantity"], r["parameter"]): r for r in rows(surrogate_folder, "sobol.csv")}
    shares = (0.0, 0.01, 0.1)
    counts = {(kind, share): [0, 0] for kind in ("first_order", "total") for share in shares}
    for r in rows(mc_folder, "sobol.csv"):
        s = surrogate.get((r["time"], r["quantity"], r["parameter"]))
        if s is None:
            continue
        relative = std[(r["time"], r["quantity"])] / peak[r["quantity"]] if peak[r["quantity"]] > 0 else 0.0
        for kind in ("first_order", "total"):
            values = [float(r[kind + "_low"]), float(r[kind + "_high"]), float(s[kind])]
            if any(v != v for v in values):
                continue
            low, high, value = values
            inside = low - slack <= value <= high + slack
            for share in shares:
                if relative >= share:
                    counts[(kind, share)][0] += inside
                    counts[(kind, share)][1] += 1
    print(f"slack {slack}: share of the surrogate's indices inside the Monte Carlo intervals")
    for kind in ("first_order", "total"):
        parts = []
        for share in shares:
            inside, n = counts[(kind, share)]
            label = "all instants" if share == 0.0 else f"std >= {share:g} of its largest"
            parts.append(f"{label}: {inside}/{n} ({100.0 * inside / max(n, 1):.1f} %)")
        print(f"  {kind:11s} " + "; ".join(parts))


if __name__ == "__main__":
    main()
