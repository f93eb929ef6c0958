#!/usr/bin/env bash
# hps's nominal closed loops against an independent scipy implementation of
# the same NLP (bench/scipy_reference.py), measured one after the other in one
# invocation, so that both see the same machine (issue 13; BENCHMARKS.md,
# "Against an independent scipy implementation").
#
#   bench/versus_scipy.sh [HPS_BUILD_DIR]      # default: build/release
#   PYTHON=/path/to/python3 bench/versus_scipy.sh
#
# 1. `hps simulate` of both paper scenarios, for the trajectory check;
# 2. bench_closed_loop's ClosedLoop/{cstr,vdp}/sqp (median of 5 wall times);
# 3. the scipy closed loops (median of 3), checked against step 1's
#    trajectories (exit 1 if they differ by more than 1e-3 of a range);
# then a table: scenario, hps ms, scipy ms, ratio. Builds nothing.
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

echo
echo "=== hps: bench_closed_loop (median of 5)"
"$bench" --benchmark_filter='ClosedLoop/(cstr|vdp)/sqp/' --benchmark_color=false \
  --benchmark_out="$work/hps.json" --benchmark_out_format=json

echo
echo "=== scipy: bench/scipy_reference.py (median of 3)"
status=0
# One BLAS thread: hps's closed loop is single-threaded, and for matrices this
# small extra BLAS threads only add contention.
OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 "$python" "$root/bench/scipy_reference.py" cstr vdp --repeats 3 --compare-with "$work/hps" \
  --json "$work/scipy.json" || status=$?
# 0: ran and agrees; 3: ran, but the trajectories differ (the table still
# prints, marked); anything else: it did not finish.
if [[ $status -ne 0 && $status -ne 3 ]]; then
  echo "versus_scipy: the scipy reference did not finish (exit $status)" >&2
  exit 1
fi

echo
echo "load:    $(uptime)"
echo
"$python" - "$work/hps.json" "$work/scipy.json" <<'EOF'
import json, sys

with open(sys.argv[1]) as f:
    medians = [b for b in json.load(f)["benchmarks"] if b.get("aggregate_name") == "median"]
with open(sys.argv[2]) as f:
    scipy = json.load(f)
units = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
# Wall time is what issue 13 asks for; CPU time beside it, because on a shared
# machine a loaded core stretches wall times more than CPU times.
print(f"{'scenario':10s} {'hps ms':>10s} {'scipy ms':>10s} {'ratio':>8s}   "
      f"{'hps CPU ms':>10s} {'scipy CPU ms':>12s} {'CPU ratio':>9s}   trajectory")
for name in ("cstr", "vdp"):
    # run_name is e.g. ClosedLoop/cstr/sqp/repeats:5
    found = [b for b in medians if b["run_name"].startswith(f"ClosedLoop/{name}/sqp/")]
    if len(found) != 1:
        sys.exit(f"versus_scipy: bench_closed_loop reported no single median for ClosedLoop/{name}/sqp")
    b = found[0]
    hps_ms = b["real_time"] * units[b["time_unit"]]
    scipy_ms = scipy[name]["median_ms"]
    agrees = "agrees" if scipy[name].get("agrees") else "DIFFERS"
    hps_cpu_ms = b["cpu_time"] * units[b["time_unit"]]
    scipy_cpu_ms = scipy[name]["cpu_median_ms"]
    print(f"{name:10s} {hps_ms:10.3f} {scipy_ms:10.1f} {scipy_ms / hps_ms:7.0f}x   "
          f"{hps_cpu_ms:10.3f} {scipy_cpu_ms:12.1f} {scipy_cpu_ms / hps_cpu_ms:8.0f}x   {agrees}")
EOF
[[ $status -eq 0 ]] || { echo "versus_scipy: the trajectories differ (see above)" >&2; exit 1; }
