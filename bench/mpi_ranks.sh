#!/usr/bin/env bash
# MPI ranks against threads on this machine (BENCHMARKS.md, "MPI ranks"):
# CSTR Monte Carlo, 1 rank x 1 thread, 1 x 2, 2 ranks x 1 thread, REPEAT
# runs each (alternating), the wall and CPU of every run and their medians,
# and rank 0's per-block message costs (--log-level info).
#
#   bench/mpi_ranks.sh                       # 2000 samples, 3 runs each, build/dev's hps
#   SAMPLES=500 REPEAT=5 HPS=build/release/tools/hps bench/mpi_ranks.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
hps=${HPS:-build/dev/tools/hps}
samples=${SAMPLES:-2000}
repeat=${REPEAT:-3}
out=$(mktemp -d "${TMPDIR:-/tmp}/hps_mpi_ranks.XXXXXX")
mpirun=(env OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun --allow-run-as-root --oversubscribe)
echo "commit $(git rev-parse --short HEAD), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $samples samples"
run() {  # name, threads, launcher...
  local name=$1 threads=$2; shift 2
  local dir="$out/$name.$i"
  "$@" "$hps" --log-level info run models/cstr_paper.toml --method mc --samples "$samples" --threads "$threads" \
    --no-progress --out "$dir" >"$dir.log" 2>&1
  python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print("%6s %8.2f s wall %8.2f s CPU (rank 0)" % (sys.argv[2], s["wall_seconds"], s["cpu_seconds"]))' \
    "$dir/summary.json" "$name"
}
for i in $(seq 1 "$repeat"); do
  run 1x1 1
  run 1x2 2
  run 2x1 1 "${mpirun[@]}" -np 2
done | tee "$out/times.txt"
echo "medians of wall seconds:"
for name in 1x1 1x2 2x1; do
  grep " $name " "$out/times.txt" | awk '{print $2}' | sort -n | awk -v n="$name" '{a[NR]=$1} END {print "  " n ": " a[int((NR+1)/2)]}'
done
echo "message costs (last 2x1 run):"
grep -h "mpi rank" "$out"/2x1."$repeat".log | sed 's/^/  /'
echo "outputs in $out"
