#!/usr/bin/python3
"""tools/plot.py on tiny synthetic hps output folders (run, compare, converge).

Run with Debian's interpreter, which has matplotlib:
    /usr/bin/python3 tests/tools/test_plot.py
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

PLOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "plot.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

STATES, INPUTS, PARAMETERS = ["CA", "T"], ["u1"], ["k0", "dH"]
QUANTITIES = STATES + INPUTS
TIMES = [0.0, 0.1, 0.2, 0.3]
LEVELS = [0.001, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 0.999]


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(str(v) for v in row) + "\n")


def summary(method, samples):
    return {
        "method": method,
        "samples": samples,
        "scenario": {
            "model": {"name": "toy", "description": "Toy reactor for tests", "time_unit": "min",
                      "states": STATES, "state_units": ["kmol/m^3", "K"],
                      "inputs": INPUTS, "input_units": ["kmol/m^3"]},
            "mpc": {"state_lower": [-1.0, -100.0], "state_upper": [1.0, 100.0],
                    "input_lower": [-1.0], "input_upper": [1.0], "x0": [0.27, 5.0]},
            "parameters": {"k0": {"distribution": "normal", "mean": 7.2e10, "std": 3.6e9},
                           "dH": {"distribution": "normal", "mean": -4.78e4, "std": 2390.0}},
        },
    }


def mean_std(q, t):
    if q == "u1":  # saturates at the lower bound, then leaves it
        return (-1.0 if t < 0.15 else -0.2 * t), (0.0 if t < 0.15 else 0.3)
    scale = 0.27 if q == "CA" else 5.0
    return scale * math.exp(-5 * t), (0.0 if t == 0 else 0.02 * scale)


def write_moments(folder, errors=False):
    """errors: the gPC error columns (folders written before them have none)."""
    rows = []
    for t in TIMES:
        for q in QUANTITIES:
            m, s = mean_std(q, t)
            skew = "nan" if s == 0 else 0.1
            rows.append([t, q, m, s * s, s, skew, "nan" if s == 0 else 3.0]
                        + ([0.05 * s, 0.1 * s * s] if errors else []))
    write_csv(os.path.join(folder, "moments.csv"),
              ["time", "quantity", "mean", "var", "std", "skewness", "kurtosis"]
              + (["mean_error", "var_error"] if errors else []), rows)


def make_gpc_run(folder, errors=True):
    os.makedirs(folder)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary("gpc", 2), f)
    write_moments(folder, errors)
    write_csv(os.path.join(folder, "sobol.csv"), ["time", "quantity", "parameter", "first_order", "total"],
              [[t, q, p, "nan" if t == 0 else (0.7 if p == "k0" else 0.25), "nan" if t == 0 else 0.75]
               for t in TIMES for q in QUANTITIES for p in PARAMETERS])
    header = ["sample", "weight", "xi_k0", "xi_dH", "k0", "dH", "terminal_level", "terminal_max_level",
              "P11", "P12", "P21", "P22", "failed"]
    write_csv(os.path.join(folder, "nodes.csv"), header, [
        [0, 0.5, -1, 0, 6.84e10, -4.78e4, 10, 0.03, 24.0, 2.2, 2.2, 0.48, 0],
        [1, 0.5, 1, 0, 7.56e10, -4.78e4, 10, 0.05, 26.0, 2.4, 2.4, 0.50, 0]])
    rows = []
    for t in TIMES:
        for q in QUANTITIES:
            m, s = mean_std(q, t)
            rows += [[t, q, level, m + s * 3 * (level - 0.5)] for level in LEVELS]
    write_csv(os.path.join(folder, "quantiles.csv"), ["time", "quantity", "level", "value"], rows)
    write_csv(os.path.join(folder, "risk.csv"), ["time", "quantity", "p_touch_lower", "p_touch_upper"],
              [[t, q, 1 if (q == "u1" and t < 0.15) else 0, 0] for t in TIMES for q in QUANTITIES])
    write_csv(os.path.join(folder, "sizing.csv"),
              ["quantity", "lower_bound", "upper_bound", "probability", "peak_abs", "p_touch_any"],
              [["CA", -1, 1, 0.999, 0.27, 0], ["T", -100, 100, 0.999, 5, 0], ["u1", -1, 1, 0.999, 1, 1]])


def make_mc_run(folder):
    os.makedirs(folder)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary("mc", 40), f)
    write_moments(folder)
    rows = []
    for t in TIMES:
        for q in QUANTITIES:
            m, s = mean_std(q, t)
            rows.append([t, q, s / math.sqrt(40), s * s / 4, m - 2 * s, m + 2 * s])
    write_csv(os.path.join(folder, "mc_errors.csv"),
              ["time", "quantity", "mean_se", "var_se", "min", "max"], rows)


def make_converge(folder):
    os.makedirs(folder)
    rows = []
    for method, setting, samples, scale in (("gpc", "order 2", 9, 0.05), ("gpc", "order 4", 25, 0.01),
                                            ("gpc", "order 8", 81, 0.0), ("mc", "50 samples", 50, 0.02),
                                            ("mc", "200 samples", 200, 0.01)):
        for q in ["x1", "x2", "u"]:
            rows.append([method, setting, samples, 0.1, q, scale, scale, scale, 2 * scale])
    write_csv(os.path.join(folder, "converge.csv"),
              ["method", "setting", "samples", "wall_seconds", "quantity", "max_mean_diff",
               "max_var_diff", "relative_mean_diff", "relative_var_diff"], rows)


def run_plot(*args):
    return subprocess.run([PYTHON, PLOT, *args], capture_output=True, text=True, timeout=300)


class PlotTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="hps_plot_test_")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def assert_figures(self, figdir, names, formats=("png", "svg")):
        for name in names:
            for fmt in formats:
                path = os.path.join(figdir, f"{name}.{fmt}")
                self.assertTrue(os.path.isfile(path), f"missing {path}")
                self.assertGreater(os.path.getsize(path), 1000, f"{path} is (nearly) empty")

    def test_gpc_run_folder(self):
        folder = os.path.join(self.tmp, "run")
        make_gpc_run(folder)
        result = run_plot(folder)
        self.assertEqual(result.returncode, 0, result.stderr)
        figdir = os.path.join(folder, "figures")
        self.assert_figures(figdir, ["terminal_sets", "sobol"]
                            + [f"{q}_band" for q in QUANTITIES] + [f"{q}_quantiles" for q in QUANTITIES])
        self.assertFalse(any("gpc_vs_mc" in f for f in os.listdir(figdir)))
        with open(os.path.join(figdir, "u1_band.svg")) as f:
            svg = f.read()
        self.assertIn("lower bound -1", svg)  # the saturated input's bound is drawn
        self.assertIn("Toy reactor for tests", svg)
        self.assertIn("estimated gPC error", svg)  # the error band

    def test_gpc_run_folder_without_error_columns(self):
        folder = os.path.join(self.tmp, "old_run")
        make_gpc_run(folder, errors=False)
        result = run_plot(folder, "--format", "svg")
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(folder, "figures", "u1_band.svg")) as f:
            self.assertNotIn("estimated gPC error", f.read())

    def test_mc_run_folder_skips_gpc_figures(self):
        folder = os.path.join(self.tmp, "mc")
        make_mc_run(folder)
        result = run_plot(folder, "--format", "png")
        self.assertEqual(result.returncode, 0, result.stderr)
        figdir = os.path.join(folder, "figures")
        self.assert_figures(figdir, [f"{q}_band" for q in QUANTITIES], formats=("png",))
        self.assertEqual(sorted(os.listdir(figdir)), sorted(f"{q}_band.png" for q in QUANTITIES))

    def test_compare_folder(self):
        folder = os.path.join(self.tmp, "compare")
        make_gpc_run(os.path.join(folder, "gpc"))
        make_mc_run(os.path.join(folder, "mc"))
        with open(os.path.join(folder, "compare.json"), "w") as f:
            json.dump({"gpc": {"samples": 2}, "mc": {"samples": 40}}, f)
        figdir = os.path.join(self.tmp, "figs")
        result = run_plot(folder, "--out", figdir, "--tmax", "0.2")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_figures(figdir, ["terminal_sets", "sobol"] + [f"{q}_band" for q in QUANTITIES]
                            + [f"{q}_{m}_gpc_vs_mc" for q in QUANTITIES for m in ("mean", "var")])
        with open(os.path.join(figdir, "u1_mean_gpc_vs_mc.svg")) as f:
            self.assertIn("estimated gPC error", f.read())
        self.assertFalse(os.path.exists(os.path.join(folder, "figures")))

    def test_converge_folder(self):
        folder = os.path.join(self.tmp, "converge")
        make_converge(folder)
        result = run_plot(folder)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_figures(os.path.join(folder, "figures"), ["convergence"])

    def test_folder_without_known_files_exits_2(self):
        folder = os.path.join(self.tmp, "empty")
        os.makedirs(folder)
        with open(os.path.join(folder, "notes.txt"), "w") as f:
            f.write("nothing here\n")
        result = run_plot(folder)
        self.assertEqual(result.returncode, 2)
        self.assertIn("not an hps output folder", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(folder, "figures")))

    def test_unknown_format_is_refused(self):
        folder = os.path.join(self.tmp, "converge")
        make_converge(folder)
        result = run_plot(folder, "--format", "png,bmp")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("bmp", result.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
