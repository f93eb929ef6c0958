"""Ctrl-C stops a study, raises KeyboardInterrupt and keeps a checkpoint;
resume=True finishes it to the bytes of an uninterrupted run."""

from pathlib import Path

import hps
from conftest import SOURCE_DIR, interrupt_once_started, run_cli

CSTR = str(SOURCE_DIR / "models" / "cstr_paper.toml")
SAMPLES = 1200


def test_sigint_stops_the_study_and_resume_finishes_it(tmp_path):
    script = Path(__file__).with_name("interrupted_study.py")
    code, out, err, ended = interrupt_once_started(script, tmp_path, CSTR, tmp_path, SAMPLES)
    print(f"SIGINT to exit: {ended:.3f} s")  # measured, not asserted (BENCHMARKS.md)
    assert code == 130, (out, err)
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
