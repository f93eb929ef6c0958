"""Ctrl-C stops a study, raises KeyboardInterrupt and keeps a checkpoint;
resume=True finishes it to the bytes of an uninterrupted run."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import hps
from conftest import SOURCE_DIR, run_cli

CSTR = str(SOURCE_DIR / "models" / "cstr_paper.toml")
SAMPLES = 1200


def test_sigint_stops_the_study_and_resume_finishes_it(tmp_path):
    script = Path(__file__).with_name("interrupted_study.py")
    child = subprocess.Popen([sys.executable, str(script), CSTR, str(tmp_path), str(SAMPLES)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not (tmp_path / "started").exists():
        assert child.poll() is None, child.communicate()
        time.sleep(0.01)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    ended = time.monotonic() - sent
    print(f"SIGINT to exit: {ended:.3f} s")  # measured, not asserted (BENCHMARKS.md)
    assert child.returncode == 130, (out, err)
    done, total = map(int, out.split("interrupted after ")[1].split(" of "))
    assert total == SAMPLES and done < SAMPLES
    checkpoint = tmp_path / "out" / "checkpoint.hpsstate"
    assert checkpoint.exists()

    result = hps.run(CSTR, method="mc", samples=SAMPLES, threads=1, out=tmp_path / "out", resume=True)
    assert result.summary["samples"] == SAMPLES
    assert not checkpoint.exists()
    run_cli("run", CSTR, "--method", "mc", "--samples", SAMPLES, "--out", tmp_path / "whole")
    for name in ("moments.csv", "mc_errors.csv"):
        assert (tmp_path / "out" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name


def test_without_resume_an_unfinished_checkpoint_is_refused(tmp_path):
    (tmp_path / "mc").mkdir()
    (tmp_path / "mc" / "checkpoint.hpsstate").write_bytes(b"x")
    try:
        hps.run(CSTR, method="mc", samples=16, out=tmp_path / "mc")
    except ValueError as e:
        assert "resume=True" in str(e)
    else:
        raise AssertionError("expected a ValueError")
