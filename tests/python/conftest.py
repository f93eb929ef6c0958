"""Shared helpers of the Python module's tests: the hps program, the source
tree, and CSV tables read back as numbers."""

import csv
import math
import os
import subprocess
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
