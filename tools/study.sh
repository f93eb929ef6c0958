#!/usr/bin/env bash
# The main job: set up, build release, run the paper's CSTR study (gPC on
# the 6 x 6 Hermite grid against the paper's 30,000-sample Monte Carlo),
# write the figures and say where everything is.
#   HPS_STUDY_MC_SAMPLES  Monte Carlo size (default: the paper's 30000)
#   HPS_STUDY_SOLVER      sqp (default: same optimum as SLSQP, ~25x faster on
#                         the CSTR) or slsqp (the paper's; ~50 min for 30000)
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/setup.sh
./tools/build.sh release >/dev/null
samples=${HPS_STUDY_MC_SAMPLES:-30000}
solver=${HPS_STUDY_SOLVER:-sqp}
out=out/cstr_paper/compare
./build/release/tools/hps compare models/cstr_paper.toml --mc-samples "$samples" --solver "$solver" --out "$out" --plot
echo
echo "study: tables above; data in $out/{gpc,mc}/, figures in $out/figures/"
