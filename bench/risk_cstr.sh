#!/usr/bin/env bash
# The event probabilities of models/cstr_risk.toml (BENCHMARKS.md, "Event
# probabilities: hps risk on the paper's CSTR"):
#   reference  a 100,000-loop Monte Carlo of the 1e-3 event "overheat";
#   estimates  subset simulation and importance sampling of it, ≤ 3,000 loops each;
#   rare       both on the rare event "cooling_demand", ≤ 10,000 loops each;
#   coverage   REPEAT (50) subset estimates of "overheat" (LEVEL_RUNS, 1000, per level) with other seeds:
#              how often the 95 % interval holds the reference;
#   coverage_importance  the same for importance sampling at IMPORTANCE_RUNS
#              (500) loops each (its own surrogate fit and biasing density per seed);
#   coverage_rare  REPEAT_RARE (30) subset estimates of "cooling_demand" (seeds 3000..,
#              RARE_LEVEL_RUNS, 2000, per level, ≤ 10,000 loops) against REFERENCE_RARE
#              (1.589e-5, importance sampling's 3,000-loop estimate of seed 2 with the
#              density fitted to the surrogate's event alone, CoV 0.04).
#   other      REPEAT_OTHER (10) subset estimates of each event of
#              bench/scenarios/cstr_other_events.toml (seeds 100..,
#              OTHER_LEVEL_RUNS, 1000, per level, ≤ 3,000 loops) against the Monte Carlo
#              references of BENCHMARKS.md ("Events the methods were not tuned on").
# SUBSET_CHAINS (delayed-acceptance, hps's default) is every subset estimate's
# --subset-chains: plain runs a closed loop per candidate (the figures BENCHMARKS.md
# gives for plain chains), delayed-acceptance screens them on the gPC surrogate (docs/risk.md).
# Each stage prints its numbers; STAGES picks some (default all).
#
#   nice -n 5 bench/risk_cstr.sh
#   STAGES="coverage" REFERENCE=1.23e-3 REPEAT=20 bench/risk_cstr.sh
#   KEEP=DIR keeps the coverage stages' risk.json files in DIR.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
hps=${HPS:-build/release/tools/hps}
scenario=models/cstr_risk.toml
stages=${STAGES:-reference estimates rare coverage coverage_importance coverage_rare other}
chains=(--subset-chains "${SUBSET_CHAINS:-delayed-acceptance}")
importance_runs=${IMPORTANCE_RUNS:-500}
repeat=${REPEAT:-50}
threads=${THREADS:-2}
[[ -x "$hps" ]] || { echo "risk_cstr: no $hps (build the release preset first)" >&2; exit 2; }
out=$(mktemp -d "${TMPDIR:-/tmp}/hps_risk.XXXXXX")
trap 'rm -rf "$out"' EXIT
echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(nproc) cpus, load $(cut -d' ' -f1-3 /proc/loadavg)"

risk() {  # name, hps risk arguments...: prints one line per event, from risk.json
  local name=$1
  shift
  local start=$SECONDS
  "$hps" risk "$scenario" --threads "$threads" --out "$out/$name" "$@" >"$out/$name.log"
  /usr/bin/python3 - "$out/$name/risk.json" "$name" $((SECONDS - start)) <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for e in j["events"]:
    cov = e["cov"] if e["cov"] is not None else float("inf")
    print(f'{sys.argv[2]:>22} {e["name"]:>15} {e["method"]:>10}  P = {e["probability"]:.4g}  '
          f'[{e["interval"][0]:.4g}, {e["interval"][1]:.4g}]  CoV {cov:.3f}  loops {e["runs"]}  hits {e["hits"]}  '
          f'{sys.argv[3]} s')
PY
}

reference=${REFERENCE:-}
for stage in $stages; do
  case $stage in
    reference)
      risk reference --event overheat --method mc --max-runs 100000 --seed 1
      reference=$(/usr/bin/python3 -c "import json; print(json.load(open('$out/reference/risk.json'))['events'][0]['probability'])")
      ;;
    estimates)
      risk subset_3000 --event overheat --method subset "${chains[@]}" --level-runs 1000 --max-runs 3000 --seed 2
      risk importance_3000 --event overheat --method importance --max-runs 3000 --seed 2
      risk auto --event overheat --method auto --max-runs 3000 --seed 2
      ;;
    rare)
      risk rare_subset --event cooling_demand --method subset "${chains[@]}" --level-runs "${RARE_LEVEL_RUNS:-2000}" \
        --max-runs 10000 --seed 2
      risk rare_importance --event cooling_demand --method importance --max-runs 3000 --seed 2
      ;;
    coverage | coverage_importance | coverage_rare)
      event=overheat first_seed=1000 against=$reference count=$repeat
      if [[ $stage == coverage ]]; then
        method=(--method subset "${chains[@]}" --level-runs "${LEVEL_RUNS:-1000}" --max-runs 3000)
      elif [[ $stage == coverage_importance ]]; then
        method=(--method importance --max-runs "$importance_runs")
      else
        event=cooling_demand first_seed=3000 against=${REFERENCE_RARE:-1.589e-5} count=${REPEAT_RARE:-30}
        method=(--method subset "${chains[@]}" --level-runs "${RARE_LEVEL_RUNS:-2000}" --max-runs 10000)
      fi
      [[ -n "$against" ]] || { echo "risk_cstr: $stage needs the reference (stage reference, or REFERENCE=p)" >&2; exit 2; }
      for ((r = 0; r < count; r++)); do
        "$hps" risk "$scenario" --event "$event" "${method[@]}" \
          --seed $((first_seed + r)) --threads "$threads" --out "$out/${stage}_$r" >/dev/null
      done
      if [[ -n ${KEEP:-} ]]; then  # the estimates' risk.json, to hold against another reference later
        mkdir -p "$KEEP"
        for ((r = 0; r < count; r++)); do cp "$out/${stage}_$r/risk.json" "$KEEP/${stage}_$r.json"; done
      fi
      /usr/bin/python3 - "$out" "$count" "$against" "$stage" <<'PY'
import json, sys, statistics
out, repeat, ref, stage = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
est = [json.load(open(f"{out}/{stage}_{r}/risk.json"))["events"][0] for r in range(repeat)]
inside = sum(e["interval"][0] <= ref <= e["interval"][1] for e in est)
p = [e["probability"] for e in est]
covs = [e["cov"] for e in est if e["cov"] is not None]
print(f"{stage}: {inside}/{repeat} {est[0]['method']} intervals hold the reference {ref:.4g}; "
      f"estimates mean {statistics.mean(p):.4g} (s.e. {statistics.stdev(p) / repeat ** 0.5:.2g}), "
      f"observed CoV {statistics.stdev(p) / statistics.mean(p):.3f}, "
      f"mean reported CoV {statistics.mean(covs):.3f}, loops {min(e['runs'] for e in est)}-{max(e['runs'] for e in est)}")
if stage != "coverage_importance":  # the intervals subset simulation's CoVs and their mixtures would give
    import math, os
    def held(cov2):
        return sum(e["probability"] * math.exp(-1.959964 * math.sqrt(math.log1p(c2))) <= ref <=
                   e["probability"] * math.exp(1.959964 * math.sqrt(math.log1p(c2))) for e, c2 in zip(est, cov2))
    a = [e["cov_uncorrelated_levels"] ** 2 for e in est]
    b = [e["cov_correlated_levels"] ** 2 for e in est]
    obs2 = (statistics.stdev(p) / statistics.mean(p)) ** 2
    print(f"  mean CoV: levels uncorrelated {statistics.mean(math.sqrt(x) for x in a):.3f}, "
          f"fully correlated {statistics.mean(math.sqrt(x) for x in b):.3f}; the level correlation the observed "
          f"CoV implies {(obs2 - statistics.mean(a)) / (statistics.mean(b) - statistics.mean(a)):.3f}")
    level_runs = est[0]["levels"][0]["runs"]  # N: level 0 runs N loops
    screened = [l for e in est for l in e["levels"][1:] if "screen" in l]
    if screened:  # delayed acceptance: what the screen passed to a closed loop, and its s
        print(f"  screen: mean pass {statistics.mean(l['screen']['pass'] for l in screened):.3f}, "
              f"mean acceptance {statistics.mean(l['acceptance'] for l in screened):.3f}, "
              f"mean levels {statistics.mean(len(e['levels']) for e in est):.2f}")
    g = [e["cov_genealogy"] for e in est]
    print(f"  the chains' family tree: mean CoV {statistics.mean(g):.3f}, intervals {held([x * x for x in g])}/{repeat}, "
          f"mean correlation of successive levels "
          f"{statistics.mean(l['correlation_with_previous'] for e in est for l in e['levels'][1:]):.3f}")
    def level_covs(e):  # δ_j of each level, from its p_j and γ_j (N points per level)
        return [math.sqrt((1 - l["probability"]) / (l["probability"] * level_runs) * (1 + l["gamma"])) for l in e["levels"]]
    for rho in (0.0, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0):  # levels i, j correlated by rho^|i-j|
        c2 = [sum(rho ** abs(i - j) * a_ * b_ for i, a_ in enumerate(d) for j, b_ in enumerate(d))
              for d in map(level_covs, est)]
        print(f"  intervals with successive levels correlated by {rho}: {held(c2)}/{repeat}")
PY
      ;;
    other)
      other=bench/scenarios/cstr_other_events.toml count=${REPEAT_OTHER:-10}
      for ((r = 0; r < count; r++)); do
        "$hps" risk "$other" --method subset "${chains[@]}" --level-runs "${OTHER_LEVEL_RUNS:-1000}" --max-runs 3000 \
          --seed $((100 + r)) --threads "$threads" --out "$out/other_$r" >/dev/null
      done
      /usr/bin/python3 - "$out" "$count" <<'PY'
import json, sys, statistics
out, repeat = sys.argv[1], int(sys.argv[2])
# Monte Carlo references (BENCHMARKS.md): ca_undershoot from 100,000 loops, the others from 30,000.
reference = {"ca_undershoot": 2.510e-3, "u1_late": 3.333e-3, "cooling_mid": 3.933e-3, "t_cold": 3.467e-3}
runs = [json.load(open(f"{out}/other_{r}/risk.json"))["events"] for r in range(repeat)]
for k, name in enumerate(reference):
    est = [events[k] for events in runs]
    p = [e["probability"] for e in est]
    ref = reference[name]
    inside = sum(e["interval"][0] <= ref <= e["interval"][1] for e in est)
    print(f"other {name:>14}: mean {statistics.mean(p):.4g}, observed CoV {statistics.stdev(p) / statistics.mean(p):.3f}, "
          f"mean reported CoV {statistics.mean(e['cov'] for e in est):.3f}, {inside}/{repeat} intervals hold {ref:.4g}, "
          f"loops {min(e['runs'] for e in est)}-{max(e['runs'] for e in est)}")
PY
      ;;
    *) echo "risk_cstr: unknown stage $stage" >&2; exit 2 ;;
  esac
done
