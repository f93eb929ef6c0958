"""hps's sparse polynomial chaos (orthogonal matching pursuit, one basis per
quantity on the trajectories' principal components) against OpenTURNS' (least
angle regression per output, corrected leave-one-out), fitted to the same
closed loops: the runs `hps run --regression --dump-samples` wrote."""

import csv
from collections import defaultdict

import numpy as np
import openturns as ot
import pytest

from conftest import SOURCE_DIR, run_cli


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def study(folder):
    """The runs' germ points (runs x d), their values (runs x outputs), and
    hps's moments and Sobol indices per output (time, quantity)."""
    nodes = read_rows(folder / "nodes.csv")
    germs = [c for c in nodes[0] if c.startswith("xi_")]
    x = np.array([[float(r[c]) for c in germs] for r in nodes])
    values = defaultdict(dict)
    for r in read_rows(folder / "samples.csv"):
        values[(float(r["time"]), r["quantity"])][int(r["sample"])] = float(r["value"])
    moments = {(float(r["time"]), r["quantity"]): r for r in read_rows(folder / "moments.csv")}
    sobol = defaultdict(dict)
    for r in read_rows(folder / "sobol.csv"):
        sobol[(float(r["time"]), r["quantity"])][r["parameter"]] = float(r["total"])
    outputs = sorted(values)
    y = np.array([[values[o][s] for o in outputs] for s in range(len(nodes))])
    return x, y, outputs, moments, sobol, [g[3:] for g in germs]


def openturns_chaos(x, y, germ_kinds, degree):
    ot.Log.Show(ot.Log.NONE)
    marginals = [ot.Normal() if kind == "normal" else ot.Uniform(-1.0, 1.0) for kind in germ_kinds]
    enumerate_function = ot.HyperbolicAnisotropicEnumerateFunction(len(marginals), 0.75)
    basis = ot.OrthogonalProductPolynomialFactory(
        [ot.StandardDistributionPolynomialFactory(m) for m in marginals], enumerate_function)
    size = enumerate_function.getStrataCumulatedCardinal(degree)
    selection = ot.LeastSquaresMetaModelSelectionFactory(ot.LARS(), ot.CorrectedLeaveOneOut())
    algorithm = ot.FunctionalChaosAlgorithm(ot.Sample(x), ot.Sample(y), ot.ComposedDistribution(marginals),
                                            ot.FixedStrategy(basis, size), ot.LeastSquaresStrategy(selection))
    algorithm.run()
    result = algorithm.getResult()
    coefficients = np.array(result.getCoefficients())
    indices = ot.FunctionalChaosSobolIndices(result)
    return result, coefficients[0], (coefficients[1:] ** 2).sum(axis=0), indices


def fit_both(tmp_path, scenario, runs, degree, every=1):
    folder = tmp_path / "regression"
    run_cli("run", SOURCE_DIR / "models" / scenario, "--method", "gpc", "--regression", "--max-runs", runs,
            "--dump-samples", "--out", folder)
    x, y, outputs, moments, sobol, names = study(folder)
    # Outputs that vary (a constant one has no expansion to compare), every
    # `every`-th instant of each quantity.
    spread = y.std(axis=0)
    keep = [j for j, o in enumerate(outputs)
            if spread[j] > 1e-6 * max(abs(y[:, j]).max(), 1e-12) and round(o[0] / 0.025) % every == 0]
    kinds = ["normal" if np.abs(x[:, i]).max() > 1.0 + 1e-12 else "uniform" for i in range(x.shape[1])]
    result, mean, variance, indices = openturns_chaos(x, y[:, keep], kinds, degree)
    return [outputs[j] for j in keep], moments, sobol, names, mean, variance, indices


def largest_by_quantity(outputs, values):
    largest = defaultdict(float)
    for o, v in zip(outputs, values):
        largest[o[1]] = max(largest[o[1]], v)
    return largest


# Two good fits of the same runs, not one computation twice: the methods
# choose their terms differently (OpenTURNS up to the degree given here per
# output, fewer in eight dimensions to keep the test short; hps up to 6,
# shared by a quantity's instants). Where a quantity has decayed to a tenth
# of its largest variance, the indices of both are loose and not compared.
@pytest.mark.parametrize("scenario, runs, degree, every, mean_share, variance_share", [
    ("cstr_paper.toml", 120, 6, 1, 0.005, 0.02),
    ("cstr8_equations.toml", 300, 3, 4, 0.02, 0.1),
])
def test_moments_and_total_indices_agree(tmp_path, scenario, runs, degree, every, mean_share, variance_share):
    outputs, moments, sobol, names, mean, variance, indices = fit_both(tmp_path, scenario, runs, degree, every)
    assert len(outputs) > 80
    hps_variance = [float(moments[o]["var"]) for o in outputs]
    peak = largest_by_quantity(outputs, hps_variance)
    agree = 0
    checked = 0
    for j, o in enumerate(outputs):
        row = moments[o]
        assert abs(float(row["mean"]) - mean[j]) <= mean_share * np.sqrt(peak[o[1]]), o
        assert abs(float(row["var"]) - variance[j]) <= variance_share * peak[o[1]], o
        if float(row["var"]) < 0.1 * peak[o[1]]:
            continue
        for i, name in enumerate(names):
            checked += 1
            agree += abs(sobol[o][name] - indices.getSobolTotalIndex(i, j)) <= 0.05
    assert checked > 100
    assert agree >= 0.95 * checked, f"{agree} of {checked} total indices within 0.05"
