"""Compares two moments.csv files: the same rows, and every mean and
variance equal to 1e-9 of that quantity's largest magnitude over time.
Exit 0 when they agree; 1 with the worst difference otherwise."""
import csv
import math
import sys
from collections import defaultdict


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(a_path, b_path, tolerance=1e-9):
    a, b = read(a_path), read(b_path)
    if len(a) != len(b) or not a:
        print(f"{a_path} has {len(a)} rows, {b_path} has {len(b)}")
        return 1
    scale = defaultdict(float)
    for row in a:
        for column in ("mean", "var"):
            scale[(row["quantity"], column)] = max(scale[(row["quantity"], column)], abs(float(row[column])))
    worst = (0.0, "")
    for ra, rb in zip(a, b):
        if (ra["time"], ra["quantity"]) != (rb["time"], rb["quantity"]):
            print(f"rows differ: {ra['time']},{ra['quantity']} against {rb['time']},{rb['quantity']}")
            return 1
        for column in ("mean", "var"):
            x, y = float(ra[column]), float(rb[column])
            if not (math.isfinite(x) and math.isfinite(y)):
                print(f"non-finite {column} of {ra['quantity']} at t = {ra['time']}: {x}, {y}")
                return 1
            relative = abs(x - y) / max(scale[(ra["quantity"], column)], 1e-300)
            if relative > worst[0]:
                worst = (relative, f"{column} of {ra['quantity']} at t = {ra['time']}: {x} against {y}")
    print(f"{len(a)} rows; largest difference {worst[0]:.3g} of the scale ({worst[1] or 'none'})")
    return 0 if worst[0] <= tolerance else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
