"""Shared helpers of the Python module's tests: the hps program, the source
tree, CSV tables read back as numbers, and a Python process sent Ctrl-C."""

import csv
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("HPS_SOURCE_DIR", Path(__file__).resolve().parents[2]))
HPS_BINARY = os.environ.get("HPS_BINARY", "")


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def cstr_paper():
    return str(SOURCE_DIR / "models" / "cstr_paper.toml")


def run_cli(*args, cwd=None):
    """Runs the hps program; fails the test with its output when it fails."""
    assert HPS_BINARY, "HPS_BINARY is not set (ctest sets it)"
    quiet = ["--no-progress"] if args[0] in ("run", "compare", "converge") else []
    done = subprocess.run([HPS_BINARY, *map(str, args), *quiet], capture_output=True, text=True, cwd=cwd)
    assert done.returncode == 0, f"hps {' '.join(map(str, args))} failed:\n{done.stdout}\n{done.stderr}"
    return done


def interrupt_once_started(script, folder, *args):
    """Runs the Python script `script` (with `folder` and `args`) in a process
    of its own, sends it SIGINT once it has written folder/started, and
    returns (exit code, stdout, stderr, seconds from the signal to the exit)."""
    child = subprocess.Popen([sys.executable, str(script), *map(str, args)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    while not (Path(folder) / "started").exists():
        assert child.poll() is None, child.communicate()
        time.sleep(0.01)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    return child.returncode, out, err, time.monotonic() - sent


def read_table(path, columns, keys=("time", "quantity")):
    """A CSV table as {(key values...): [numbers of `columns`]}: each text read
    by float(), which gives back the very double the program printed (it
    prints the shortest text that reads back exactly)."""
    table = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = tuple(float(row[k]) if k in ("time", "level") else (int(row[k]) if k == "sample" else row[k])
                        for k in keys)
            table[key] = [float(row[c]) for c in columns]
    return table


def same_double(a, b):
    """Bit for bit: equal, or both NaN."""
    return (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1, a) == math.copysign(1, b))
