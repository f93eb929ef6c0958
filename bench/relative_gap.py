#!/usr/bin/env python3
"""The largest gap of a study's means and variances to a reference, in units
of the quantity's largest spread: per quantity max_t |mean - ref mean| over
max_t ref std, and max_t |var - ref var| over max_t ref var, the largest over
the quantities, in per cent (the 20-parameter chain's "within 1 % of the
largest sigma / sigma^2").

usage: bench/relative_gap.py REFERENCE_FOLDER STUDY_FOLDER [STUDY_FOLDER ...]
"""
import csv
import sys


def table(folder):
    with open(f"{folder}/moments.csv") as f:
        return {(row["time"], row["quantity"]): row for row in csv.DictReader(f)}


def relative_gaps(reference, study):
    worst_mean = worst_var = 0.0
    for q in sorted({q for _, q in reference}):
        keys = [k for k in reference if k[1] == q]
        largest_std = max(float(reference[k]["std"]) for k in keys)
        largest_var = max(float(reference[k]["var"]) for k in keys)
        if not largest_std > 0:
            continue
        worst_mean = max(worst_mean, max(abs(float(study[k]["mean"]) - float(reference[k]["mean"])) for k in keys) / largest_std)
        worst_var = max(worst_var, max(abs(float(study[k]["var"]) - float(reference[k]["var"])) for k in keys) / largest_var)
    return worst_mean, worst_var


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    reference = table(sys.argv[1])
    for folder in sys.argv[2:]:
        m, v = relative_gaps(reference, table(folder))
        print(f"{folder}: mean gap {100 * m:.3f} % of the largest std, variance gap {100 * v:.3f} % of the largest var")


if __name__ == "__main__":
    main()
