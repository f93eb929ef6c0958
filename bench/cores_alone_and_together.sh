#!/usr/bin/env bash
# Is a sample dearer on 2 threads because of hps, or because of the machine?
# (docs/performance-history.md, "The 2-thread speed-up and this VM's two cores".) A study
# (STUDY: `hps run` arguments, default the CSTR Monte Carlo of 400 draws),
# REPEAT rounds of four runs, each round:
#   alone on cpu 0; alone on cpu 1 (1 thread, pinned with taskset);
#   two 1-thread processes at once, one pinned to each cpu;
#   one process, 2 threads, on both cpus;
# the mean closed-loop time of each run (summary.json) and its wall time.
# If the 2-thread process's loop time is the mean of the two cpus' own, the
# threads cost each other nothing and the speed-up is the cores' speeds.
#
#   bench/cores_alone_and_together.sh           # 4 rounds, build/release's hps
#   STUDY="models/vdp_paper.toml" REPEAT=6 HPS=build/dev/tools/hps bench/cores_alone_and_together.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
hps=${HPS:-build/release/tools/hps}
read -r -a study <<<"${STUDY:-models/cstr_paper.toml --method mc --samples 400}"
repeat=${REPEAT:-4}
[[ -x "$hps" ]] || { echo "cores_alone_and_together: no $hps (build the release preset first)" >&2; exit 2; }
[[ "$(nproc)" -ge 2 ]] || { echo "cores_alone_and_together: needs 2 cpus, this machine has $(nproc)" >&2; exit 2; }
out=$(mktemp -d "${TMPDIR:-/tmp}/hps_cores.XXXXXX")
trap 'rm -rf "$out"' EXIT
echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(nproc) cpus, load $(cut -d' ' -f1-3 /proc/loadavg), hps run ${study[*]}"

run() {  # cpus, threads, name: prints "loop_ms wall_s"
  local dir="$out/$3"
  taskset -c "$1" "$hps" run "${study[@]}" --threads "$2" --surrogate-samples 0 --no-progress --out "$dir" \
    >"$dir.log" 2>&1
  python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print("%.3f %.3f" % (1e3 * s["mean_closed_loop_seconds"], s["wall_seconds"]))' \
    "$dir/summary.json"
}

printf "%5s | %-15s | %-15s | %-15s %-15s | %-15s | %s\n" round "alone cpu 0" "alone cpu 1" "together cpu 0" "together cpu 1" \
  "2 threads" "mean of alone"
printf "%5s | %-15s | %-15s | %-15s %-15s | %-15s | %s\n" "" "ms/loop, s" "ms/loop, s" "ms/loop, s" "ms/loop, s" \
  "ms/loop, s" "ms/loop"
for i in $(seq 1 "$repeat"); do
  alone0=$(run 0 1 "alone0.$i")
  alone1=$(run 1 1 "alone1.$i")
  run 0 1 "together0.$i" >"$out/t0" &
  run 1 1 "together1.$i" >"$out/t1"
  wait
  both=$(run 0,1 2 "threads2.$i")
  mean=$(awk -v a="${alone0% *}" -v b="${alone1% *}" 'BEGIN {printf "%.3f", (a + b) / 2}')
  printf "%5d | %-15s | %-15s | %-15s %-15s | %-15s | %s\n" "$i" "$alone0" "$alone1" "$(cat "$out/t0")" \
    "$(cat "$out/t1")" "$both" "$mean"
done
