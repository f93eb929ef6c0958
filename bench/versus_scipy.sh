#!/usr/bin/env bash
# hps's nominal closed loops against an independent scipy implementation of
# the same NLP (bench/scipy_reference.py), measured side by side in one
# invocation (BENCHMARKS.md, "Closed loops against an independent scipy
# implementation").
#
#   bench/versus_scipy.sh [HPS_BUILD_DIR]      # default: build/release
#   ROUNDS=7 CPU=1 PYTHON=/path/to/python3 bench/versus_scipy.sh
#
# 1. `hps simulate` of both paper scenarios, for the trajectory check;
# 2. ROUNDS rounds (default 5), all pinned to one cpu (CPU, default 0), each:
#    bench_closed_loop's ClosedLoop/{cstr,vdp}/sqp (median of 5 wall times),
#    then one scipy closed loop of each, checked against step 1's
#    trajectories (exit 1 if they differ by more than 1e-3 of a range);
# then a table per round and the medians over the rounds of the times and
# of the rounds' ratios. On a shared VM a core's speed can change by 30 %
# from one minute to the next (docs/performance-history.md, "The 2-thread speed-up and
# this VM's two cores"): the two programs are timed on the same core within
# seconds of each other, and the ratio is taken per round. Builds nothing.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build/release}" 2>/dev/null && pwd)" || {
  echo "versus_scipy: no build directory '${1:-$root/build/release}' (build the release preset first)" >&2
  exit 2
}
# Debian's interpreter by default: python3-scipy installs for it, and a python3
# earlier on PATH (pyenv, a venv) may have no scipy.
python="${PYTHON:-/usr/bin/python3}"
hps="$build/tools/hps"
bench="$build/bench/bench_closed_loop"
for exe in "$hps" "$bench"; do
  [[ -x "$exe" ]] || { echo "versus_scipy: missing $exe (build the release preset first)" >&2; exit 2; }
done
"$python" -c 'import numpy, scipy, tomllib' 2>/dev/null || {
  echo "versus_scipy: $python cannot import numpy, scipy and tomllib (apt-get install python3-scipy; python >= 3.11)" >&2
  exit 2
}

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

cpu_model="$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
echo "machine: $(nproc) cores (nproc), ${cpu_model:-unknown CPU}"
echo "load:    $(uptime)"
echo "commit:  $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo "hps:     $build"
echo "python:  $("$python" -c 'import sys, numpy, scipy; print(sys.version.split()[0], "numpy", numpy.__version__, "scipy", scipy.__version__)')"
echo "date:    $(date -u '+%Y-%m-%d %H:%M:%S UTC')"

echo
echo "=== hps simulate (the trajectories the scipy loops are checked against)"
for name in cstr vdp; do
  file="$root/models/${name}_paper.toml"
  "$hps" simulate "$file" --out "$work/hps/$name" >"$work/simulate_$name.txt"
  echo "$name: $file -> $work/hps/$name"
done

rounds=${ROUNDS:-5}
cpu=${CPU:-0}
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "versus_scipy: ROUNDS must be a positive whole number, not '$rounds'" >&2; exit 2; }
taskset -c "$cpu" true 2>/dev/null || { echo "versus_scipy: CPU=$cpu is not a cpu of this machine (taskset -c $cpu failed)" >&2; exit 2; }
status=0
for round in $(seq 1 "$rounds"); do
  echo
  echo "=== round $round of $rounds, cpu $cpu: bench_closed_loop (median of 5), then bench/scipy_reference.py (one loop each)"
  taskset -c "$cpu" "$bench" --benchmark_filter='ClosedLoop/(cstr|vdp)/sqp/' --benchmark_color=false \
    --benchmark_out="$work/hps.$round.json" --benchmark_out_format=json >"$work/hps.$round.txt"
  # One BLAS thread: hps's closed loop is single-threaded, and for matrices
  # this small extra BLAS threads only add contention.
  round_status=0
  OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 taskset -c "$cpu" "$python" "$root/bench/scipy_reference.py" cstr vdp \
    --repeats 1 --compare-with "$work/hps" --json "$work/scipy.$round.json" || round_status=$?
  # 0: ran and agrees; 3: ran, but the trajectories differ (the table still
  # prints, marked); anything else: it did not finish.
  if [[ $round_status -ne 0 && $round_status -ne 3 ]]; then
    echo "versus_scipy: the scipy reference did not finish (exit $round_status)" >&2
    exit 1
  fi
  [[ $round_status -eq 0 ]] || status=$round_status
done

echo
echo "load:    $(uptime)"
echo
"$python" - "$work" "$rounds" <<'EOF'
import json, statistics, sys

work, rounds = sys.argv[1], int(sys.argv[2])
units = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
rows = {"cstr": [], "vdp": []}  # per round: hps ms, scipy ms, hps CPU ms, scipy CPU ms, agrees
for r in range(1, rounds + 1):
    with open(f"{work}/hps.{r}.json") as f:
        medians = [b for b in json.load(f)["benchmarks"] if b.get("aggregate_name") == "median"]
    with open(f"{work}/scipy.{r}.json") as f:
        scipy = json.load(f)
    for name in rows:
        # run_name is e.g. ClosedLoop/cstr/sqp/repeats:5
        found = [b for b in medians if b["run_name"].startswith(f"ClosedLoop/{name}/sqp/")]
        if len(found) != 1:
            sys.exit(f"versus_scipy: bench_closed_loop reported no single median for ClosedLoop/{name}/sqp")
        b = found[0]
        rows[name].append((b["real_time"] * units[b["time_unit"]], scipy[name]["median_ms"],
                           b["cpu_time"] * units[b["time_unit"]], scipy[name]["cpu_median_ms"],
                           bool(scipy[name].get("agrees"))))
# Wall time is what the targets are set in; CPU time beside it, because on a shared
# machine a loaded core stretches wall times more than CPU times.
header = (f"{'scenario':10s} {'round':>6s} {'hps ms':>10s} {'scipy ms':>10s} {'ratio':>8s}   "
          f"{'hps CPU ms':>10s} {'scipy CPU ms':>12s} {'CPU ratio':>9s}   trajectory")
print(header)
for name, runs in rows.items():
    for r, (h, s, hc, sc, agrees) in enumerate(runs, 1):
        print(f"{name:10s} {r:6d} {h:10.3f} {s:10.1f} {s / h:7.0f}x   {hc:10.3f} {sc:12.1f} {sc / hc:8.0f}x   "
              f"{'agrees' if agrees else 'DIFFERS'}")
print()
print(f"medians over the {rounds} rounds (the ratio: the median of the rounds' ratios)")
print(header)
for name, runs in rows.items():
    def med(i):
        return statistics.median(run[i] for run in runs)
    ratio = statistics.median(run[1] / run[0] for run in runs)
    cpu_ratio = statistics.median(run[3] / run[2] for run in runs)
    agrees = "agrees" if all(run[4] for run in runs) else "DIFFERS"
    print(f"{name:10s} {'all':>6s} {med(0):10.3f} {med(1):10.1f} {ratio:7.0f}x   {med(2):10.3f} {med(3):12.1f} "
          f"{cpu_ratio:8.0f}x   {agrees}")
EOF
[[ $status -eq 0 ]] || { echo "versus_scipy: the trajectories differ (see above)" >&2; exit 1; }
