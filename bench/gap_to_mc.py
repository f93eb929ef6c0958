#!/usr/bin/env python3
"""Largest gPC-MC gap in MC standard errors, and the coverage of the gPC's
estimated error, for one or more gPC output folders against one Monte Carlo
folder (both written by `hps run`). The same rules as `hps compare`: the gap
in standard errors skips instants whose MC spread is below the solver
resolution; coverage is max over instants of (|gap| - 3 s.e.) / estimate
(<= 1: covered), and `uncovered` counts the (instant, moment) pairs above 1.

usage: bench/gap_to_mc.py MC_FOLDER GPC_FOLDER [GPC_FOLDER ...]
"""
import csv
import json
import math
import sys


def read(folder, name):
    with open(f"{folder}/{name}") as f:
        return {(row["time"], row["quantity"]): row for row in csv.DictReader(f)}


def gap(mc_folder, folder):
    """The largest gaps in MC standard errors (with where), the coverage and
    the uncovered count of one gPC folder against one MC folder."""
    mc = read(mc_folder, "moments.csv")
    se = read(mc_folder, "mc_errors.csv")
    resolution = json.load(open(f"{mc_folder}/summary.json"))["noise_floor"]["resolution"]
    g = read(folder, "moments.csv")
    summary = json.load(open(f"{folder}/summary.json"))
    best = {"mean": (0.0, ""), "var": (0.0, "")}
    coverage = {"mean": -math.inf, "var": -math.inf}
    uncovered = 0
    for key, m in mc.items():
        t, q = key
        row = g[key]
        for moment, se_key, err_key in (("mean", "mean_se", "mean_error"), ("var", "var_se", "var_error")):
            gap = abs(float(row[moment]) - float(m[moment]))
            s = float(se[key][se_key])
            est = float(row[err_key])
            if math.isnan(gap):
                continue
            excess = gap - 3 * s
            c = excess / max(est, 1e-300) if excess <= 0 else (excess / est if est > 0 else math.inf)
            coverage[moment] = max(coverage[moment], c)
            uncovered += c > 1
            resolved = math.sqrt(max(float(m["var"]), 0.0)) >= resolution.get(q, 0.0)
            if resolved and s > 0 and gap / s > best[moment][0]:
                best[moment] = (gap / s, f"{q}, t = {float(t):g}")
    return {"loops": summary["samples"], "best": best, "coverage": coverage, "uncovered": uncovered}


def main():
    mc_folder, gpc_folders = sys.argv[1], sys.argv[2:]
    print("| grid | closed loops | largest mean gap / s.e. | largest variance gap / s.e. | coverage mean / var | uncovered |")
    print("|---|---|---|---|---|---|")
    for folder in gpc_folders:
        r = gap(mc_folder, folder)
        best, coverage = r["best"], r["coverage"]
        print(f"| {folder} | {r['loops']} | {best['mean'][0]:.1f} ({best['mean'][1]}) | "
              f"{best['var'][0]:.1f} ({best['var'][1]}) | {coverage['mean']:.2f} / {coverage['var']:.2f} | {r['uncovered']} |")


if __name__ == "__main__":
    main()
