#!/usr/bin/env bash
# The main job: set up, build release, run the paper's CSTR study (gPC on
# the 6 x 6 Hermite grid against a converged Monte Carlo), write the figures
# and say where everything is.
#   HPS_STUDY_MC_SAMPLES  Monte Carlo size (default below; the paper used 30000)
#   HPS_STUDY_SOLVER      slsqp (the paper's) or sqp
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/setup.sh
./tools/build.sh release >/dev/null
samples=${HPS_STUDY_MC_SAMPLES:-2000}
solver=${HPS_STUDY_SOLVER:-slsqp}
out=out/cstr_paper/compare
./build/release/tools/hps compare models/cstr_paper.toml --mc-samples "$samples" --solver "$solver" --out "$out" --plot
echo
echo "study: tables above; data in $out/{gpc,mc}/, figures in $out/figures/"
