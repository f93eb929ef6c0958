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
run() {  # name, command...
  local name=$1; shift
  local dir="$out/$name.$i"
  "$@" run models/cstr_paper.toml --method mc --samples "$samples" --no-progress --log-level info \
    --out "$dir" >"$dir.log" 2>&1
  python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print(f"{sys.argv[2]:>6} {s[\"wall_seconds\"]:8.2f} s wall {s[\"cpu_seconds\"]:8.2f} s CPU (rank 0)")' \
    "$dir/summary.json" "$name"
}
for i in $(seq 1 "$repeat"); do
  run 1x1 "$hps" --threads 1
  run 1x2 "$hps" --threads 2
  run 2x1 "${mpirun[@]}" -np 2 "$hps" --threads 1
done | tee "$out/times.txt"
echo "medians of wall seconds:"
for name in 1x1 1x2 2x1; do
  grep " $name " "$out/times.txt" | awk '{print $2}' | sort -n | awk -v n="$name" '{a[NR]=$1} END {print "  " n ": " a[int((NR+1)/2)]}'
done
echo "message costs (last 2x1 run):"
grep -h "mpi rank" "$out"/2x1."$repeat".log | sed 's/^/  /'
echo "outputs in $out"
