#!/usr/bin/env python3
"""Pools Monte Carlo studies of one scenario (other seeds, same sampling)
into one reference folder, so that a study can be judged against a truth
whose own error is several times smaller than a single reference's.

The pooled moments are those of all the samples together: the mean
Σ N_i m_i / N and the population variance Σ N_i (v_i + (m_i − m)²) / N,
exactly what one study of all N samples reports. mc_errors.csv holds the
pooled standard errors (each study's weighted by N_i / N, added in
squares), or, with --judged-scale, the first study's, so that
bench/judge_moments.py then reads every gap in the unit of the reference
that is judged, with that reference's own error taken out.
summary.json is the first study's, with the pooled sample count and the
folders pooled.

usage: bench/pool_references.py [--judged-scale] OUT_FOLDER MC_FOLDER MC_FOLDER [MC_FOLDER ...]
"""
import csv
import json
import math
import os
import sys


def read_table(folder, name):
    with open(os.path.join(folder, name)) as f:
        return list(csv.DictReader(f))


def sample_count(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    if summary.get("method") != "mc":
        sys.exit(f"{folder}: not a Monte Carlo study (summary.json method is {summary.get('method')!r})")
    return summary["used_samples"], summary


def write_table(path, header, rows):
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def pool(out, folders, judged_scale):
    counts, summaries = zip(*(sample_count(f) for f in folders))
    total = sum(counts)
    moments = [read_table(f, "moments.csv") for f in folders]
    errors = [read_table(f, "mc_errors.csv") for f in folders]
    keys = [(r["time"], r["quantity"]) for r in moments[0]]
    for f, table in zip(folders, moments + errors):
        if [(r["time"], r["quantity"]) for r in table] != keys:
            sys.exit(f"{f}: its instants and quantities differ from {folders[0]}'s")
    pooled_moments, pooled_errors = [], []
    for row, key in enumerate(keys):
        means = [float(m[row]["mean"]) for m in moments]
        variances = [float(m[row]["var"]) for m in moments]
        mean = sum(n * m for n, m in zip(counts, means)) / total
        variance = sum(n * (v + (m - mean) ** 2) for n, m, v in zip(counts, means, variances)) / total
        pooled_moments.append([*key, repr(mean), repr(variance), repr(math.sqrt(variance))])
        if judged_scale:
            mean_se, var_se = errors[0][row]["mean_se"], errors[0][row]["var_se"]
        else:
            mean_se, var_se = (repr(math.sqrt(sum((n / total * float(e[row][column])) ** 2
                                                  for n, e in zip(counts, errors))))
                               for column in ("mean_se", "var_se"))
        pooled_errors.append([*key, mean_se, var_se])
    os.makedirs(out, exist_ok=True)
    write_table(os.path.join(out, "moments.csv"), ["time", "quantity", "mean", "var", "std"], pooled_moments)
    write_table(os.path.join(out, "mc_errors.csv"), ["time", "quantity", "mean_se", "var_se"], pooled_errors)
    summary = dict(summaries[0])
    summary["used_samples"] = summary["samples"] = total
    summary["pooled_from"] = [os.path.abspath(f) for f in folders]
    summary["pooled_errors"] = "the first study's (judged scale)" if judged_scale else "pooled"
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)


if __name__ == "__main__":
    args = sys.argv[1:]
    judged = "--judged-scale" in args
    args = [a for a in args if a != "--judged-scale"]
    if len(args) < 3:
        sys.exit(__doc__)
    pool(args[0], args[1:], judged)
