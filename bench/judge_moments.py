#!/usr/bin/env python3
"""How close a study's means and variances are to a Monte Carlo reference,
in the reference's standard errors, at every instant where the reference's
spread is above the solver resolution (summary.json's noise floor).

For each study folder (gPC: moments.csv with mean_error/var_error; Monte
Carlo: moments.csv and mc_errors.csv) it prints, per moment:
  worst    the largest |study - reference| / reference s.e.
  <=2      the share of instants within 2 reference s.e.
  cover    whether |gap| <= estimate + 3 s.e. at every instant (gPC's
           estimated error, or 3 of a Monte Carlo study's own s.e.)
  tight    the median of estimate / max(|gap|, s.e.) (gPC only)
and one line PASS/FAIL against: worst <= 3, <=2 at 95 % or more, covered.

usage: bench/judge_moments.py REFERENCE_MC_FOLDER STUDY_FOLDER [STUDY_FOLDER ...]
"""
import csv
import json
import math
import statistics
import sys


def table(folder, name):
    with open(f"{folder}/{name}") as f:
        return {(row["time"], row["quantity"]): row for row in csv.DictReader(f)}


def measure(reference, folder):
    """Per moment ("mean", "var"): worst, within2 (a share), covered, tight
    (None for Monte Carlo) and instants, as the module's doc says."""
    ref = table(reference, "moments.csv")
    ref_se = table(reference, "mc_errors.csv")
    resolution = json.load(open(f"{reference}/summary.json"))["noise_floor"]["resolution"]
    study = table(folder, "moments.csv")
    try:
        own_se = table(folder, "mc_errors.csv")
    except FileNotFoundError:
        own_se = None
    out = {}
    for moment, se_key, err_key in (("mean", "mean_se", "mean_error"), ("var", "var_se", "var_error")):
        ratios, tight, covered = [], [], True
        for key, r in ref.items():
            t, q = key
            if not float(r["std"]) > resolution[q]:
                continue
            s = float(ref_se[key][se_key])
            if not s > 0:
                continue
            gap = abs(float(study[key][moment]) - float(r[moment]))
            ratios.append(gap / s)
            if own_se is not None:
                est = 3.0 * float(own_se[key][se_key])
            else:
                est = float(study[key][err_key])
                tight.append(est / max(gap, s))
            covered = covered and gap <= est + 3.0 * s
        out[moment] = {"worst": max(ratios), "within2": sum(x <= 2 for x in ratios) / len(ratios),
                       "covered": covered, "tight": statistics.median(tight) if tight else None,
                       "instants": len(ratios)}
    return out


def judge(reference, folder):
    result, passed, lines = measure(reference, folder), True, []
    for moment, m in result.items():
        passed = passed and m["worst"] <= 3 and m["within2"] >= 0.95 and m["covered"]
        lines.append(f"  {moment:4s} worst {m['worst']:6.2f} s.e.  <=2 {100 * m['within2']:5.1f} %  "
                     f"cover {'yes' if m['covered'] else 'NO '}" +
                     (f"  tight {m['tight']:5.2f}" if m["tight"] is not None else "") +
                     f"  ({m['instants']} instants)")
    print(f"{folder}: {'PASS' if passed else 'FAIL'}")
    print("\n".join(lines))
    return passed


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    results = [judge(sys.argv[1], f) for f in sys.argv[2:]]
    sys.exit(0 if all(results) else 1)
