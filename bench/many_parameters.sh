#!/usr/bin/env bash
# The gap to a 30,000-sample Monte Carlo against closed loops, per method, on
# the two many-parameter scenarios (BENCHMARKS.md, "Many uncertain
# parameters"): prints one judge line per study (bench/judge_moments.py) and
# draws docs/many_parameters_gap_vs_loops.png.
#
#   nice -n 5 bench/many_parameters.sh                 # makes the references too (~5 CPU minutes)
#   REF8=ref8 REF20=ref20 bench/many_parameters.sh     # with references made before:
#     hps run models/cstr8_equations.toml --method mc --samples 30000 --seed 2019 --out ref8
#     hps run models/oscillator_chain20.toml --method mc --samples 30000 --seed 2019 --out ref20
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
hps=${HPS:-build/release/tools/hps}
[[ -x "$hps" ]] || { echo "many_parameters: no $hps (build the release preset first)" >&2; exit 2; }
out=$(mktemp -d "${TMPDIR:-/tmp}/hps_many.XXXXXX")
trap 'rm -rf "$out"' EXIT
echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(nproc) cpus, load $(cut -d' ' -f1-3 /proc/loadavg)"

run() {  # folder, hps run arguments...
  local folder=$1
  shift
  "$hps" run "$@" --no-progress --out "$out/$folder" >"$out/$folder.log"
}

reference() {  # variable name, scenario
  local given=${!1:-}
  if [[ -n "$given" ]]; then
    echo "$given"
  else
    run "$1" "$2" --method mc --samples 30000 --seed 2019
    echo "$out/$1"
  fi
}

figure_args=()
for scenario in cstr8_equations oscillator_chain20; do
  file=models/$scenario.toml
  if [[ $scenario == cstr8_equations ]]; then
    ref=$(reference REF8 "$file")
    loops="200 500 1000"
  else
    ref=$(reference REF20 "$file")
    loops="100 300 1000"
  fi
  declare -A family=()
  for n in $loops; do
    run "$scenario.mc$n" "$file" --method mc --samples "$n"
    run "$scenario.cv$n" "$file" --method mc --samples "$n" --control-variate
    run "$scenario.reg$n" "$file" --method gpc --regression --max-runs "$n"
    run "$scenario.auto$n" "$file" --method gpc --max-runs "$n"
    for m in mc cv reg auto; do family[$m]+="${family[$m]:+,}$out/$scenario.$m$n"; done
  done
  folders=()
  for m in mc cv reg auto; do for n in $loops; do folders+=("$out/$scenario.$m$n"); done; done
  /usr/bin/python3 bench/judge_moments.py "$ref" "${folders[@]}" | sed "s|$out/||" || true
  figure_args+=("@$scenario=$ref" "Monte Carlo=${family[mc]}" "control variate=${family[cv]}"
                "sparse regression=${family[reg]}" "--max-runs alone=${family[auto]}")
  unset family
done
/usr/bin/python3 bench/many_parameters_figure.py docs/many_parameters_gap_vs_loops.png "${figure_args[@]}"
echo "wrote docs/many_parameters_gap_vs_loops.png"
