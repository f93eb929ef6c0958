#!/usr/bin/env bash
# Builds the release preset and runs every benchmark binary, writing each one's
# console table (<name>.txt) and JSON (<name>.json) to build/release/bench/results/.
#
#   bench/run_benchmarks.sh                           # everything
#   bench/run_benchmarks.sh --benchmark_filter=cstr   # extra flags go to every binary
#   JOBS=4 bench/run_benchmarks.sh                    # build parallelism (default 2)
#
# Each benchmark sets its own repetition count and reports only aggregates
# (median, mean, stddev, cv); --benchmark_repetitions=N overrides the count.
# Timings are only meaningful on a quiet machine: nothing else compiling.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bin="build/release/bench"
out="$bin/results"

cpu_model="$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
header="$(
  echo "machine: $(nproc) cores (nproc), ${cpu_model:-unknown CPU}"
  echo "load:    $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min)"
  echo "commit:  $(git rev-parse HEAD 2>/dev/null || echo unknown)$(git diff --quiet HEAD 2>/dev/null || echo ' (with uncommitted changes)')"
  echo "date:    $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
)"
echo "$header"
echo

cmake --preset release >/dev/null
cmake --build --preset release -j"${JOBS:-2}" --target hps_benchmarks

mkdir -p "$out"
echo "$header" >"$out/machine.txt"
for exe in "$bin"/bench_*; do
  [[ -f "$exe" && -x "$exe" ]] || continue
  name="$(basename "$exe")"
  echo
  echo "=== $name"
  "$exe" --benchmark_out="$out/$name.json" --benchmark_out_format=json \
    --benchmark_counters_tabular=true --benchmark_color=false "$@" | tee "$out/$name.txt"
done
echo
echo "results in $out"
