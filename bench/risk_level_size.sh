#!/usr/bin/env bash
# Subset simulation with its level size N from the budget (no --level-runs;
# docs/risk.md), on models/cstr_risk.toml: the default-seed run of "overheat"
# with --max-runs 3000, REPEAT (50) seeds 1.. of it against REFERENCE (the
# 10^6-loop 9.46e-4) and the 100,000-loop interval [LOW, HIGH], and
# REPEAT_RARE (10) seeds 1.. of "cooling_demand" with --max-runs 10000 against
# REFERENCE_RARE (1.667e-5). Prints a table per stage; STAGES picks some.
# LEVEL_RUNS=N gives every run --level-runs N instead (for comparison).
#
#   nice -n 5 bench/risk_level_size.sh
#   STAGES="rare" REPEAT_RARE=5 bench/risk_level_size.sh
#   STAGES="overheat" LEVEL_RUNS=1400 bench/risk_level_size.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
hps=${HPS:-build/release/tools/hps}
scenario=models/cstr_risk.toml
threads=${THREADS:-2}
stages=${STAGES:-default overheat rare}
given=()
[[ -n ${LEVEL_RUNS:-} ]] && given=(--level-runs "$LEVEL_RUNS")
[[ -x "$hps" ]] || { echo "risk_level_size: no $hps (build the release preset first)" >&2; exit 2; }
out=$(mktemp -d "${TMPDIR:-/tmp}/hps_level_size.XXXXXX")
trap 'rm -rf "$out"' EXIT
echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(nproc) cpus, load $(cut -d' ' -f1-3 /proc/loadavg)"

table() {  # folder prefix, count, reference, low, high
  /usr/bin/python3 - "$@" <<'PY'
import json, statistics, sys
prefix, count, ref, low, high = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
est = [json.load(open(f"{prefix}_{r}/risk.json"))["events"][0] for r in range(count)]
p = [e["probability"] for e in est]
covs = [e["cov"] for e in est if e["cov"] is not None]
n = sorted({e["levels"][0]["runs"] for e in est})  # level 0 is N loops
print(f"| seeds | {count} |")
print(f"| N (level_runs) | {', '.join(str(x) for x in n)} |")
print(f"| loops | {min(e['runs'] for e in est)}-{max(e['runs'] for e in est)} (mean {statistics.mean(e['runs'] for e in est):.0f}) |")
levels = [len(e["levels"]) for e in est]
print(f"| levels (seeds) | {', '.join(f'{m}: {levels.count(m)}' for m in sorted(set(levels)))} |")
print(f"| complete | {sum(e['complete'] for e in est)}/{count} |")
print(f"| mean of the estimates | {statistics.mean(p):.4g} (s.e. {statistics.stdev(p) / count ** 0.5:.2g}) |")
print(f"| observed CoV | {statistics.stdev(p) / statistics.mean(p):.3f} |")
print(f"| mean reported CoV | {statistics.mean(covs):.3f} ({min(covs):.3f}-{max(covs):.3f}) |")
print(f"| intervals holding {ref:.4g} | {sum(e['interval'][0] <= ref <= e['interval'][1] for e in est)}/{count} |")
if low > 0:
    print(f"| estimates inside [{low:.4g}, {high:.4g}] | {sum(low <= x <= high for x in p)}/{count} |")
passes = [l["screen"]["pass"] for e in est for l in e["levels"][1:] if "screen" in l]
if passes:
    print(f"| screen pass share per level (mean) | {statistics.mean(passes):.3f} ({min(passes):.2f}-{max(passes):.2f}) |")
PY
}

for stage in $stages; do
  case $stage in
    default)
      "$hps" risk "$scenario" --event overheat --method subset --max-runs 3000 "${given[@]}" --threads "$threads" --out "$out/default" |
        sed 's/^/  /'
      ;;
    overheat | rare)
      if [[ $stage == overheat ]]; then
        event=overheat budget=3000 count=${REPEAT:-50} ref=${REFERENCE:-9.46e-4} low=${LOW:-8.679e-4} high=${HIGH:-1.282e-3}
      else
        event=cooling_demand budget=10000 count=${REPEAT_RARE:-10} ref=${REFERENCE_RARE:-1.667e-5} low=0 high=0
      fi
      for ((r = 0; r < count; r++)); do
        "$hps" risk "$scenario" --event "$event" --method subset --max-runs "$budget" "${given[@]}" --seed $((r + 1)) \
          --threads "$threads" --out "$out/${stage}_$r" >/dev/null
      done
      echo "$event, --max-runs $budget, seeds 1-$count, N ${LEVEL_RUNS:-from the budget}:"
      table "$out/$stage" "$count" "$ref" "$low" "$high"
      ;;
    *) echo "risk_level_size: unknown stage $stage" >&2; exit 2 ;;
  esac
done
