"""The Python call against the program for the same study: the 36-loop gPC
CSTR study with the program's outputs written (BENCHMARKS.md, "Python
module and NetCDF").

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py [repeats]
"""

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import hps

root = Path(__file__).resolve().parents[1]
scenario = str(root / "models" / "cstr_paper.toml")
binary = str(root / "build" / "release" / "tools" / "hps")
repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 7


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


with tempfile.TemporaryDirectory() as folder:
    cli, call, process, first_call, imports = [], [], [], [], []
    for i in range(repeats):  # interleaved, so that the machine's load falls on both alike
        cli.append(timed(lambda: subprocess.run([binary, "run", scenario, "--method", "gpc", "--no-progress",
                                                 "--out", f"{folder}/cli{i}"], check=True, capture_output=True)))
        call.append(timed(lambda: hps.run(scenario, method="gpc", out=f"{folder}/py{i}")))
        child = ("import time; t0 = time.perf_counter(); import hps; t1 = time.perf_counter(); "
                 f"hps.run({scenario!r}, method='gpc', out='{folder}/pp{i}'); "
                 "print(t1 - t0, time.perf_counter() - t1)")
        done = []
        process.append(timed(lambda: done.append(subprocess.run([sys.executable, "-c", child], check=True,
                                                                capture_output=True, text=True).stdout)))
        imported, called = map(float, done[0].split())
        imports.append(imported)
        first_call.append(called)
    for name, t in (("hps run (process)", cli), ("hps.run() call, warm process", call),
                    ("hps.run() call, first in its process", first_call), ("import hps", imports),
                    ("python -c 'import hps; hps.run()'", process)):
        print(f"{name:36s} median {statistics.median(t):.3f} s  (min {min(t):.3f}, max {max(t):.3f})")
    print(f"call over program: {100 * (statistics.median(call) / statistics.median(cli) - 1):+.1f} % (warm), "
          f"{100 * (statistics.median(first_call) / statistics.median(cli) - 1):+.1f} % (first call); "
          f"whole Python process over program: {100 * (statistics.median(process) / statistics.median(cli) - 1):+.1f} %")
