#!/usr/bin/env bash
# The main job: set up, build release, and run the study.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/setup.sh
./tools/build.sh release
./build/release/tools/hps-demo
