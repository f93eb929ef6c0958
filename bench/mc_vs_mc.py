#!/usr/bin/env python3
"""How far two independent Monte Carlo runs of one scenario (different
seeds, both written by `hps run --method mc`) lie apart, in units of their
combined standard error sqrt(se_1^2 + se_2^2), largest over the instants
and quantities, with the same skipping rule as bench/gap_to_mc.py (instants
whose spread is below the solver resolution do not count).

Each difference is, up to the sampling, a standard normal variable; so the
largest one is a draw of the largest |z| that sampling noise alone gives
over these instants. That is the yardstick for a criterion such as "every
gPC moment within 2 standard errors of the Monte Carlo": a gPC answer with
no error at all shows, against one MC, gaps of that size.

usage: bench/mc_vs_mc.py MC_FOLDER_1 MC_FOLDER_2
"""
import json
import math
import sys

from gap_to_mc import read  # the same CSV reading as the gPC-MC gaps


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    first, second = sys.argv[1], sys.argv[2]
    m1, m2 = read(first, "moments.csv"), read(second, "moments.csv")
    e1, e2 = read(first, "mc_errors.csv"), read(second, "mc_errors.csv")
    if m1.keys() != m2.keys():
        sys.exit(f"{first} and {second} do not hold the same instants and quantities")
    resolution = json.load(open(f"{first}/summary.json"))["noise_floor"]["resolution"]
    largest = {"mean": (0.0, ""), "var": (0.0, "")}
    counted = {"mean": 0, "var": 0}
    above_two = {"mean": 0, "var": 0}
    for key, a in m1.items():
        t, q = key
        if math.sqrt(max(float(a["var"]), 0.0)) < resolution.get(q, 0.0):
            continue
        for moment, se_key in (("mean", "mean_se"), ("var", "var_se")):
            se = math.hypot(float(e1[key][se_key]), float(e2[key][se_key]))
            if not se > 0:
                continue
            z = abs(float(a[moment]) - float(m2[key][moment])) / se
            counted[moment] += 1
            above_two[moment] += z > 2
            if z > largest[moment][0]:
                largest[moment] = (z, f"{q}, t = {float(t):g}")
    for moment in ("mean", "var"):
        z, where = largest[moment]
        print(f"{moment:5s} largest |z| {z:.2f} ({where}); {above_two[moment]} of {counted[moment]} above 2")


if __name__ == "__main__":
    main()
