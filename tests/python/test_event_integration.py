"""Events checked on the plant's integration grid (check = "integration")
against independent computations: a damped oscillator sampled about once per
period swings to its troughs between the sample instants, where no instant
sees them. The worst margin hps finds there is compared with scipy's DOP853
integration of the same ODE under the same piecewise-constant inputs, and the
probability Monte Carlo gives with the closed form of the oscillator's
first trough under the controller's first (held) input."""

import csv
import json
import math

import numpy as np
import pytest
from scipy import integrate, stats

from conftest import run_cli

OMEGA = 10.0  # rad/s: a period of 0.628 s, against a sample time of 0.63 s

SCENARIO = """
description = "damped oscillator sampled about once per period"

[model]
name = "slow_sampled_oscillator"
time_unit = "s"
states = [
  {{ name = "p", unit = "m", target = 0.0, lower = -100.0, upper = 100.0 }},
  {{ name = "v", unit = "m/s", target = 0.0, lower = -1000.0, upper = 1000.0 }},
]
inputs = [ {{ name = "f", unit = "N", lower = -20.0, upper = 20.0 }} ]
parameters = [ {{ name = "zeta", unit = "1", nominal = 0.1 }} ]

[model.constants]
w = {omega}
gain = {gain}

[model.equations]
p = "v"
v = "-w * w * p - 2 * zeta * w * v + gain * f"

[model.steady_input]
f = "0 * p"

[parameters.zeta]
distribution = "uniform"
lower = 0.05
upper = 0.15

[mpc]
nodes = 10
horizon = 0.63
sample_time = 0.63
final_time = 1.89
Q = [1.0, 0.01]
R = [0.1]
x0 = [1.0, 0.0]
state_lower = [-100.0, -1000.0]
state_upper = [100.0, 1000.0]
input_lower = [-20.0]
input_upper = [20.0]

[mpc.terminal]
gain = "lqr"
level = 1.0e6

[study]
method = "mc"

[study.mc]
samples = 10
seed = 1

[[events]]
name = "trough"
quantity = "p"
below = {level}
window = [0.2, 1.5]
check = "integration"

[[events]]
name = "trough_at_instants"
quantity = "p"
below = {level}
window = [0.2, 1.5]

[[events]]
name = "edge"
quantity = "p"
below = 0.0
window = [0.0, 0.25]
check = "integration"
"""


def scenario_file(tmp_path, gain, level):
    path = tmp_path / f"oscillator_{gain}.toml"
    path.write_text(SCENARIO.format(omega=OMEGA, gain=gain, level=level))
    return path


def risk(path, out, *options):
    run_cli("risk", path, "--method", "mc", "--seed", "5", "--threads", "2", "--out", out, *options)
    return {e["name"]: e for e in json.loads((out / "risk.json").read_text())["events"]}


def piecewise_constant_inputs(trajectory):
    times, inputs = [], []
    with open(trajectory, newline="") as f:
        for row in csv.DictReader(f):
            if row["quantity"] == "f":
                times.append(float(row["time"]))
                inputs.append(float(row["value"]))
    return np.array(times), np.array(inputs)


def worst_below(zeta, gain, times, inputs, window, level):
    """max over the window of level − p(t), by DOP853 over each sample
    interval with its input held, on a fine grid of its dense output."""
    x = np.array([1.0, 0.0])
    worst, where = -math.inf, math.nan
    for k in range(len(times) - 1):
        u = inputs[k]
        rhs = lambda t, s: [s[1], -OMEGA**2 * s[0] - 2 * zeta * OMEGA * s[1] + gain * u]
        sol = integrate.solve_ivp(rhs, (times[k], times[k + 1]), x, method="DOP853", rtol=1e-10, atol=1e-12,
                                  dense_output=True)
        a, b = max(times[k], window[0]), min(times[k + 1], window[1])
        if a <= b:
            grid = np.linspace(a, b, 20001)
            margins = level - sol.sol(grid)[0]
            i = int(np.argmax(margins))
            if margins[i] > worst:
                worst, where = margins[i], grid[i]
        x = sol.y[:, -1]
    return worst, where


def test_the_worst_margin_between_instants_is_scipys(tmp_path):
    # Every loop hits (the troughs go below −0.2), so every loop's margin is recorded.
    path = scenario_file(tmp_path, gain=1.0, level=-0.2)
    events = risk(path, tmp_path / "risk", "--max-runs", "4")
    trough, instants, edge = events["trough"], events["trough_at_instants"], events["edge"]
    assert trough["check"] == "integration" and "check" not in instants
    assert trough["hits"] == 4 and edge["hits"] == 4
    for i, hit in enumerate(trough["hit_samples"]):
        zeta = hit["theta"]["zeta"]
        out = tmp_path / f"simulate{i}"
        run_cli("simulate", path, "--theta", f"zeta={zeta!r}", "--out", out)
        times, inputs = piecewise_constant_inputs(out / "trajectory.csv")
        assert np.ptp(inputs) > 0.1, "the controller should act"
        expected, where = worst_below(zeta, 1.0, times, inputs, (0.2, 1.5), -0.2)
        assert hit["margin"] == pytest.approx(expected, rel=1e-6)
        assert hit["time"] == pytest.approx(where, abs=2e-4)
        assert not any(abs(hit["time"] - t) < 1e-3 for t in times), "the trough should lie between instants"
        # The same loop (same seed, same index) at its instants sees less.
        at_instants = [h for h in instants["hit_samples"] if h["theta"]["zeta"] == zeta]
        assert not at_instants or at_instants[0]["margin"] < hit["margin"] - 0.1
        # A window ending between instants: its edge counts, interpolated.
        edge_hit = edge["hit_samples"][i]
        assert edge_hit["theta"]["zeta"] == zeta
        expected, where = worst_below(zeta, 1.0, times, inputs, (0.0, 0.25), 0.0)
        assert edge_hit["margin"] == pytest.approx(expected, rel=1e-6)
        assert edge_hit["time"] == pytest.approx(where, abs=2e-4)


def first_trough(zeta, f0):
    """p at the first trough, t = π/ω_d, in closed form: inside the first
    sample interval, where the input is held at f0, p(t) = c + (1 − c)
    e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t) with c = f0/ω², from p = 1, v = 0."""
    c = f0 / OMEGA**2
    wd = OMEGA * math.sqrt(1 - zeta * zeta)
    return c - (1 - c) * math.exp(-zeta * OMEGA * math.pi / wd), math.pi / wd


def first_input(path, zeta, out):
    run_cli("simulate", path, "--theta", f"zeta={zeta!r}", "--out", out)
    times, inputs = piecewise_constant_inputs(out / "trajectory.csv")
    return inputs[0]


def test_monte_carlo_sees_between_instants_what_no_instant_sees(tmp_path):
    # p stays positive at every instant (about a period apart) for every ζ of
    # the study; its first trough, between instants, goes below −0.7 for
    # ζ < ζ*, found by bisection on the closed form of the trough under the
    # controller's first input: P = (ζ* − 0.05)/0.1 for ζ uniform on [0.05, 0.15].
    level = -0.7
    path = scenario_file(tmp_path, gain=1.0, level=level)
    below = lambda zeta: first_trough(zeta, first_input(path, zeta, tmp_path / "bisection"))[0] < level
    lo, hi = 0.05, 0.15
    assert below(lo) and not below(hi)
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if below(mid) else (lo, mid)
    p = (lo - 0.05) / 0.10
    assert 0.2 < p < 0.8
    events = risk(path, tmp_path / "risk", "--max-runs", "400")
    trough, instants = events["trough"], events["trough_at_instants"]
    assert instants["hits"] == 0 and instants["probability"] == 0.0
    assert trough["runs"] == 400 and trough["failed_runs"] == 0
    # hits ~ B(400, p): within 4.5 standard deviations, and p inside the
    # 99.9 % Clopper–Pearson interval.
    hits = trough["hits"]
    assert abs(hits - 400 * p) < 4.5 * math.sqrt(400 * p * (1 - p))
    lower = stats.beta.ppf(0.0005, hits, 400 - hits + 1)
    upper = stats.beta.ppf(0.9995, hits + 1, 400 - hits)
    assert lower <= p <= upper
    for i, hit in enumerate(trough["hit_samples"][:8]):
        zeta = hit["theta"]["zeta"]
        value, when = first_trough(zeta, first_input(path, zeta, tmp_path / f"hit{i}"))
        assert zeta < hi
        assert hit["margin"] == pytest.approx(level - value, rel=1e-7)
        assert hit["time"] == pytest.approx(when, abs=1e-6)


def test_the_surrogate_models_the_margin_between_instants(tmp_path):
    # Importance sampling's biasing density comes from the gPC surrogate; a
    # surrogate of the instants would see no event at all (p > 0 at every
    # instant). The surrogate's estimate is checked against a Monte Carlo of
    # true loops, importance sampling's interval against the same.
    path = scenario_file(tmp_path, gain=1.0, level=-0.7)
    text = path.read_text().replace('method = "mc"', 'method = "gpc"\n\n[study.gpc]\ngrid = "tensor"\npoints = [8]\n'
                                    'order = 6\nbasis = "total"', 1)
    path.write_text(text)
    reference = risk(path, tmp_path / "mc", "--event", "trough", "--max-runs", "1000")["trough"]
    out = tmp_path / "importance"
    run_cli("risk", path, "--event", "trough", "--method", "importance", "--max-runs", "300", "--seed", "2",
            "--threads", "2", "--out", out)
    trough = json.loads((out / "risk.json").read_text())["events"][0]
    assert trough["surrogate"]["runs"] == 8
    assert trough["surrogate"]["probability"] > 0.2
    assert trough["surrogate"]["probability"] == pytest.approx(reference["probability"], abs=0.05)
    assert trough["interval"][0] <= reference["interval"][1] and reference["interval"][0] <= trough["interval"][1]


def test_python_gives_the_programs_numbers_and_the_check(tmp_path):
    import hps

    path = scenario_file(tmp_path, gain=1.0, level=-0.2)
    risk(path, tmp_path / "cli", "--max-runs", "6")
    cli = json.loads((tmp_path / "cli" / "risk.json").read_text())
    ours = hps.risk(str(path), method="mc", max_runs=6, seed=5, threads=1)
    assert ours.document == cli
    assert ours["trough"].check == "integration" and ours["trough_at_instants"].check == "instants"
    assert list(ours["trough"].hit_time) == [h["time"] for h in cli["events"][0]["hit_samples"]]
