"""Risk estimates that the test interrupts with SIGINT (test_risk_interrupt.py):
writes `started` once the first batch of closed loops is reported, then
reports how it ended. One thread: the signal has two batches' time
(seconds) to arrive before the end."""

import sys
from pathlib import Path

import hps

scenario, folder, runs = sys.argv[1], Path(sys.argv[2]), int(sys.argv[3])
marker = folder / "started"
last = [0, 0]


def progress(done, total, failed):
    last[:] = [done, total]
    if done > 0 and not marker.exists():
        marker.write_text(str(done))


try:
    hps.risk(scenario, method="mc", max_runs=runs, seed=2, threads=1, checkpoint_seconds=60,
             out=folder / "out", progress=progress)
except KeyboardInterrupt:
    print(f"interrupted after {last[0]} of {last[1]}")
    sys.exit(130)
print("finished")
