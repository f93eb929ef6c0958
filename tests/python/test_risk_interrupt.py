"""hps.risk's progress and its stop: the progress callable sees the closed
loops of each batch with the estimate's total; an exception it raises, or
Ctrl-C, stops the estimates well before their end and is raised, the
checkpoint then holding whole batches only, and resume=True finishes them
to the document of an uninterrupted run."""

from pathlib import Path

import pytest

import hps
from conftest import SOURCE_DIR, interrupt_once_started

EVENTS = """
[[events]]
name = "warm"
quantity = "T"
above = 3.7
window = [0.025, 3.0]
"""
BATCH = 1024  # a Monte Carlo batch of closed loops
RUNS = 3 * BATCH + 28


@pytest.fixture(scope="module")
def scenario_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("risk_interrupt") / "cstr_warm.toml"
    path.write_text((SOURCE_DIR / "models" / "cstr_paper.toml").read_text() + EVENTS)
    return str(path)


@pytest.fixture(scope="module")
def whole(scenario_path):
    return hps.risk(scenario_path, method="mc", max_runs=RUNS, seed=2, threads=2)


def recorder(seen):
    return lambda done, total, failed: seen.append((done, total, failed))


def test_progress_counts_the_batches_up_to_the_total(scenario_path, whole):
    seen = []
    r = hps.risk(scenario_path, method="mc", max_runs=RUNS, seed=2, threads=2, progress=recorder(seen))
    assert r.document == whole.document  # progress changes nothing
    assert seen, "never called"
    assert all(total == RUNS for _, total, _ in seen)
    dones = [done for done, _, _ in seen]
    assert dones == sorted(dones)
    # Reported after whole batches: 1024, 2048, 3072, then the last 28.
    assert all(done % BATCH == 0 or done == RUNS for done in dones)
    assert seen[-1] == (RUNS, RUNS, whole["warm"].failed_runs)


class Enough(Exception):
    pass


def test_an_exception_of_progress_stops_the_estimates_and_resume_finishes_them(scenario_path, whole, tmp_path):
    out = tmp_path / "out"
    first = []

    def stop_at_first_report(done, total, failed):
        first.append((done, total))
        raise Enough

    # checkpoint_seconds=60: no checkpoint falls due while it runs; the stop writes it.
    # One thread: the stop has two batches' time (seconds) to arrive before the end.
    with pytest.raises(Enough):
        hps.risk(scenario_path, method="mc", max_runs=RUNS, seed=2, threads=1, checkpoint_seconds=60,
                 out=str(out), progress=stop_at_first_report)
    assert len(first) == 1
    assert first[0][1] == RUNS and 0 < first[0][0] < RUNS
    assert (out / "checkpoint.hpsstate").exists()
    assert not (out / "risk.json").exists()  # nothing published

    seen = []
    resumed = hps.risk(scenario_path, method="mc", max_runs=RUNS, seed=2, threads=2, out=str(out), resume=True,
                       progress=recorder(seen))
    # The resumed estimate's total is what the checkpoint did not hold.
    kept = RUNS - seen[0][1]
    print(f"kept {kept} of {RUNS} closed loops")  # measured, not asserted beyond the bounds below
    assert kept >= first[0][0]  # every batch reported before the stop
    assert kept % BATCH == 0  # whole batches only: the one cut off was dropped
    assert kept < RUNS  # it stopped before the end
    assert seen[-1][0] == seen[-1][1]
    assert resumed.document == whole.document
    assert not (out / "checkpoint.hpsstate").exists()


def test_sigint_raises_keyboard_interrupt_and_keeps_the_checkpoint(scenario_path, whole, tmp_path):
    script = Path(__file__).with_name("interrupted_risk.py")
    code, out, err, ended = interrupt_once_started(script, tmp_path, scenario_path, tmp_path, RUNS)
    print(f"SIGINT to exit: {ended:.3f} s")  # measured, not asserted
    assert code == 130, (out, err)
    done, total = map(int, out.split("interrupted after ")[1].split(" of "))
    assert total == RUNS and done < RUNS
    assert (tmp_path / "out" / "checkpoint.hpsstate").exists()
    assert not (tmp_path / "out" / "risk.json").exists()
    resumed = hps.risk(scenario_path, method="mc", max_runs=RUNS, seed=2, threads=2, out=str(tmp_path / "out"),
                       resume=True)
    assert resumed.document == whole.document


def test_poll_seconds_must_be_positive(scenario_path):
    from hps import _hps
    s = hps.load(scenario_path)
    with pytest.raises(ValueError, match="poll_seconds"):
        _hps.risk(s._native, [("method", "mc"), ("max_runs", "10")], None, 0.0)
