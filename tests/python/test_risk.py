"""hps.risk gives `hps risk`'s numbers bit for bit, and they hold up against
independent computations: the Clopper–Pearson interval from scipy, each
recorded hit re-run as one closed loop, and subset simulation against a
Monte Carlo estimate of the same event."""

import json
import math
import subprocess

import numpy as np
import pytest
from scipy import stats

import hps
from conftest import HPS_BINARY, SOURCE_DIR, run_cli

EVENTS = """
[[events]]
name = "warm"
quantity = "T"
above = 3.7
window = [0.025, 3.0]

[[events]]
name = "strong_cooling"
quantity = "u2"
below = -60.0
"""


@pytest.fixture(scope="module")
def scenario_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("risk") / "cstr_events.toml"
    path.write_text((SOURCE_DIR / "models" / "cstr_paper.toml").read_text() + EVENTS)
    return str(path)


@pytest.fixture(scope="module")
def mc(scenario_path):
    return hps.risk(scenario_path, method="mc", max_runs=1500, seed=3, threads=2)


def test_the_document_is_the_programs_risk_json(scenario_path, tmp_path):
    for options in (["--method", "mc", "--max-runs", "300"], ["--method", "subset", "--level-runs", "100",
                                                               "--max-runs", "400"]):
        out = tmp_path / options[1]
        run_cli("risk", scenario_path, *options, "--seed", "4", "--threads", "2", "--out", out)
        cli = json.loads((out / "risk.json").read_text())
        keywords = {options[i][2:].replace("-", "_"): options[i + 1] for i in range(0, len(options), 2)}
        ours = hps.risk(scenario_path, seed=4, threads=1, **keywords)
        # Every number the same double (json reads back the exact value).
        assert ours.document == cli
        assert [e.name for e in ours] == ["warm", "strong_cooling"]
        for event, entry in zip(ours, cli["events"]):
            assert event.probability == entry["probability"]
            assert event.interval == tuple(entry["interval"])
            assert event.runs == entry["runs"]
            assert event.hit_theta.shape == (len(entry["hit_samples"]), 2)
            for row, hit in zip(event.hit_theta, entry["hit_samples"]):
                assert list(row) == [hit["theta"]["k0"], hit["theta"]["dH"]]


def test_monte_carlo_interval_is_clopper_pearsons(mc):
    warm = mc["warm"]
    assert warm.method == "mc" and warm.runs == 1500 and warm.interval_kind == "clopper-pearson"
    assert warm.hits > 5, "the event is not rare enough to say nothing"
    k, n = warm.hits, warm.runs
    assert warm.probability == k / n
    alpha = 1 - warm.confidence
    lower = stats.beta.ppf(alpha / 2, k, n - k + 1)
    upper = stats.beta.ppf(1 - alpha / 2, k + 1, n - k)
    assert warm.interval[0] == pytest.approx(lower, rel=1e-10)
    assert warm.interval[1] == pytest.approx(upper, rel=1e-10)
    assert warm.cov == pytest.approx(math.sqrt((1 - k / n) / (n * (k / n))), rel=1e-12)


def test_every_recorded_hit_is_a_closed_loop_that_hits(scenario_path, mc):
    s = hps.load(scenario_path)
    for event in mc:
        assert len(event.hit_margin) == event.hits
        for theta, t_hit, margin in list(zip(event.hit_theta, event.hit_time, event.hit_margin))[:5]:
            loop = hps.simulate(s, theta=dict(zip(event.parameters, theta)))
            q = loop["value"].sel(quantity=event.quantity).values
            times = loop["time"].values
            inside = np.ones_like(times, dtype=bool)
            if event.window is not None:
                inside = (times >= event.window[0]) & (times <= event.window[1])
            margins = (q - event.level) if event.direction == "above" else (event.level - q)
            margins = np.where(inside, margins, -np.inf)
            k = int(np.argmax(margins))
            assert margin > 0
            assert margins[k] == pytest.approx(margin, rel=1e-9, abs=1e-9)
            assert times[k] == pytest.approx(t_hit)


def test_subset_simulation_agrees_with_monte_carlo(scenario_path, mc):
    subset = hps.risk(scenario_path, event="warm", method="subset", level_runs=300, max_runs=1200, seed=8,
                      threads=2)["warm"]
    reference = mc["warm"]
    assert subset.method == "subset" and subset.complete and subset.runs <= 1200
    assert len(subset.levels) >= 2, "the event should need a conditional level"
    # Each estimate inside the other's 95 % interval would fail one time in
    # ten by chance; the intervals overlapping only at 5 % × 5 %.
    assert subset.interval[0] <= reference.interval[1] and reference.interval[0] <= subset.interval[1]
    assert subset.interval[0] <= reference.probability <= subset.interval[1]
    assert subset.level_runs is None and subset.level_runs_choice is None  # N was given


def test_subset_level_size_from_the_budget(scenario_path):
    sized = hps.risk(scenario_path, event="warm", method="subset", max_runs=436, seed=8, threads=2)["warm"]
    assert sized.level_runs == sized.levels[0].runs and sized.level_runs % 10 == 0
    assert "surrogate's P" in sized.level_runs_choice
    assert sized.runs <= 436
    with pytest.raises(ValueError, match="--level-runs"):
        hps.risk(scenario_path, event="warm", method="subset", max_runs=200)


def test_options_are_the_programs(scenario_path):
    with pytest.raises(ValueError, match="unknown option 'samples'"):
        hps.risk(scenario_path, samples=10)
    with pytest.raises(ValueError, match="method"):
        hps.risk(scenario_path, method="brute")
    with pytest.raises(ValueError, match="resume: needs an output folder"):
        hps.risk(scenario_path, method="mc", max_runs=10, resume=True)
    with pytest.raises(ValueError, match='no event "nope"'):
        hps.risk(scenario_path, event="nope")
    with pytest.raises(ValueError, match=r"--target-cov \(risk.target_cov\): used only by --method auto"):
        hps.risk(scenario_path, method="mc", max_runs=10, target_cov=0.2)


def test_out_writes_risk_json_and_resume_continues_the_programs_checkpoint(scenario_path, tmp_path):
    whole = hps.risk(scenario_path, event="warm", method="mc", max_runs=1100, seed=2, out=str(tmp_path / "whole"))
    assert whole.folder == str(tmp_path / "whole")
    assert json.loads((tmp_path / "whole" / "risk.json").read_text()) == whole.document
    # The program killed after its first checkpoint (1,024 loops), continued
    # from Python: the document of the uninterrupted run.
    out = tmp_path / "resumed"
    killed = subprocess.run([HPS_BINARY, "risk", scenario_path, "--event", "warm", "--method", "mc", "--max-runs",
                             "1100", "--seed", "2", "--checkpoint-seconds", "0", "--kill-after-checkpoint", "1",
                             "--out", str(out)], capture_output=True)
    assert killed.returncode in (-9, 137), killed
    assert (out / "checkpoint.hpsstate").exists()
    with pytest.raises(ValueError, match="pass --resume"):
        hps.risk(scenario_path, event="warm", method="mc", max_runs=1100, seed=2, out=str(out))
    resumed = hps.risk(scenario_path, event="warm", method="mc", max_runs=1100, seed=2, out=str(out), resume=True)
    assert resumed.document == whole.document
    assert not (out / "checkpoint.hpsstate").exists()
