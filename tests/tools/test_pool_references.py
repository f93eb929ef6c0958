#!/usr/bin/python3
"""bench/pool_references.py on synthetic Monte Carlo folders: the pooled
moments must be numpy's over all the samples together.

Run with Debian's interpreter, which has numpy:
    /usr/bin/python3 tests/tools/test_pool_references.py
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

POOL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench", "pool_references.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
TIMES = ["0", "0.5", "1"]
QUANTITIES = ["CA", "u1"]


def write_study(folder, samples, method="mc", times=TIMES):
    """A Monte Carlo folder as hps writes it, from samples[i, t, q]."""
    os.makedirs(folder)
    n = samples.shape[0]
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"method": method, "samples": n, "used_samples": n,
                   "noise_floor": {"resolution": {q: 0.0 for q in QUANTITIES}}}, f)
    with open(os.path.join(folder, "moments.csv"), "w", newline="") as m, \
            open(os.path.join(folder, "mc_errors.csv"), "w", newline="") as e:
        moments, errors = csv.writer(m), csv.writer(e)
        moments.writerow(["time", "quantity", "mean", "var", "std", "skewness", "kurtosis"])
        errors.writerow(["time", "quantity", "mean_se", "var_se", "min", "max"])
        for t, time in enumerate(times):
            for q, name in enumerate(QUANTITIES):
                x = samples[:, t, q]
                var = x.var()  # hps reports the population variance
                moments.writerow([time, name, repr(x.mean()), repr(var), repr(np.sqrt(var)), 0, 3])
                errors.writerow([time, name, repr(np.sqrt(x.var(ddof=1) / n)), repr(0.1 * var), x.min(), x.max()])


def read(folder, name):
    with open(os.path.join(folder, name)) as f:
        return list(csv.DictReader(f))


class PoolReferences(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        rng = np.random.default_rng(7)
        # Three studies of different sizes and, on purpose, different means.
        self.sets = [rng.normal(loc, 1.0 + loc, size=(n, len(TIMES), len(QUANTITIES)))
                     for n, loc in ((50, 0.0), (80, 0.3), (120, -0.2))]
        self.folders = []
        for i, s in enumerate(self.sets):
            folder = os.path.join(self.tmp.name, f"mc{i}")
            write_study(folder, s)
            self.folders.append(folder)

    def tearDown(self):
        self.tmp.cleanup()

    def pool(self, *options, folders=None):
        out = os.path.join(self.tmp.name, "pooled")
        result = subprocess.run([PYTHON, POOL, *options, out, *(folders or self.folders)],
                                capture_output=True, text=True)
        return out, result

    def test_pooled_moments_are_those_of_all_samples(self):
        out, result = self.pool()
        self.assertEqual(result.returncode, 0, result.stderr)
        everything = np.concatenate(self.sets)
        rows = read(out, "moments.csv")
        self.assertEqual(len(rows), len(TIMES) * len(QUANTITIES))
        for row in rows:
            t, q = TIMES.index(row["time"]), QUANTITIES.index(row["quantity"])
            x = everything[:, t, q]
            self.assertAlmostEqual(float(row["mean"]), x.mean(), places=12)
            self.assertAlmostEqual(float(row["var"]), x.var(), places=12)
            self.assertAlmostEqual(float(row["std"]), x.std(), places=12)
        summary = json.load(open(os.path.join(out, "summary.json")))
        self.assertEqual(summary["used_samples"], len(everything))

    def test_pooled_standard_errors_weigh_each_study_by_its_share(self):
        out, result = self.pool()
        self.assertEqual(result.returncode, 0, result.stderr)
        counts = [len(s) for s in self.sets]
        errors = [read(f, "mc_errors.csv") for f in self.folders]
        for row, pooled in enumerate(read(out, "mc_errors.csv")):
            for column in ("mean_se", "var_se"):
                expected = np.sqrt(sum((n / sum(counts) * float(e[row][column])) ** 2 for n, e in zip(counts, errors)))
                self.assertAlmostEqual(float(pooled[column]), expected, places=14)

    def test_pooled_mean_error_is_one_study_of_all_samples(self):
        # Studies of one distribution: the pooled standard error of the mean
        # is that of one study of all their samples, up to the spread of
        # the studies' own variance estimates.
        rng = np.random.default_rng(11)
        sets = [rng.normal(0.5, 2.0, size=(n, len(TIMES), len(QUANTITIES))) for n in (400, 600, 1000)]
        folders = []
        for i, s in enumerate(sets):
            folders.append(os.path.join(self.tmp.name, f"same{i}"))
            write_study(folders[-1], s)
        out, result = self.pool(folders=folders)
        self.assertEqual(result.returncode, 0, result.stderr)
        everything = np.concatenate(sets)
        for row in read(out, "mc_errors.csv"):
            x = everything[:, TIMES.index(row["time"]), QUANTITIES.index(row["quantity"])]
            self.assertAlmostEqual(float(row["mean_se"]) / np.sqrt(x.var(ddof=1) / len(x)), 1.0, delta=0.05)

    def test_judged_scale_keeps_the_first_studys_errors(self):
        out, result = self.pool("--judged-scale")
        self.assertEqual(result.returncode, 0, result.stderr)
        first = read(self.folders[0], "mc_errors.csv")
        for row, pooled in enumerate(read(out, "mc_errors.csv")):
            self.assertEqual(pooled["mean_se"], first[row]["mean_se"])
            self.assertEqual(pooled["var_se"], first[row]["var_se"])

    def test_refuses_a_gpc_folder_and_other_instants(self):
        gpc = os.path.join(self.tmp.name, "gpc")
        write_study(gpc, self.sets[0], method="gpc")
        _, result = self.pool(folders=[self.folders[0], gpc])
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("not a Monte Carlo study", result.stderr)
        other = os.path.join(self.tmp.name, "other_times")
        write_study(other, self.sets[1], times=["0", "0.25", "1"])
        _, result = self.pool(folders=[self.folders[0], other])
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("instants and quantities differ", result.stderr)


if __name__ == "__main__":
    unittest.main()
