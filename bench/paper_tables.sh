#!/usr/bin/env bash
# The paper's Tables 3 and 4 on this machine: gPC (CSTR 6 x 6 nodes, Van der
# Pol 20 x 20) against Monte Carlo, with hps compare. Writes the tables and
# both runs' outputs to build/release/bench/results/paper_tables/.
#
#   bench/paper_tables.sh                     # CSTR MC 30000 (the paper's), VdP MC 10000
#   CSTR_MC=2000 VDP_MC=2000 bench/paper_tables.sh
#   SOLVER=sqp bench/paper_tables.sh          # the structure-aware SQP instead of SLSQP
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
out=build/release/bench/results/paper_tables
mkdir -p "$out"
cpu_model="$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
{
  echo "machine: $(nproc) cores (nproc), ${cpu_model:-unknown CPU}"
  echo "load:    $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min)"
  echo "commit:  $(git rev-parse HEAD 2>/dev/null || echo unknown)"
  echo "date:    $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
  echo "solver:  ${SOLVER:-slsqp}"
} | tee "$out/machine.txt"
cmake --preset release >/dev/null
cmake --build --preset release -j"${JOBS:-2}" --target hps >/dev/null
hps=build/release/tools/hps
echo; echo "== Table 3: CSTR"
"$hps" compare models/cstr_paper.toml --mc-samples "${CSTR_MC:-30000}" --solver "${SOLVER:-slsqp}" \
  --out "$out/cstr" | tee "$out/table3_cstr.txt"
echo; echo "== Table 4: Van der Pol"
"$hps" compare models/vdp_paper.toml --mc-samples "${VDP_MC:-10000}" --solver "${SOLVER:-slsqp}" \
  --out "$out/vdp" | tee "$out/table4_vdp.txt"
