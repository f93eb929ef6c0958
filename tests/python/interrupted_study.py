"""A study that the test interrupts with SIGINT (test_interrupt.py): writes
`started` once some samples are done, then reports how it ended."""

import sys
from pathlib import Path

import hps

scenario, folder, samples = sys.argv[1], Path(sys.argv[2]), int(sys.argv[3])
marker = folder / "started"
last = [0, 0]


def progress(done, total, failed):
    last[:] = [done, total]
    if done >= 64 and not marker.exists():
        marker.write_text(str(done))


try:
    hps.run(scenario, method="mc", samples=samples, threads=2, checkpoint_seconds=0, out=folder / "out",
            progress=progress)
except KeyboardInterrupt:
    print(f"interrupted after {last[0]} of {last[1]}")
    sys.exit(130)
print("finished")
