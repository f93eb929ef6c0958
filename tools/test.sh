#!/usr/bin/env bash
# Sets up, builds and runs every test with ctest. By default the release
# build (what CI runs: it must finish in 20 minutes on 2 cores, and the
# sanitizer build alone takes ~12); set HPS_TEST_PRESETS="release asan" (or
# "release asan tsan") to add the sanitizer builds, as before every landing.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/setup.sh
for preset in ${HPS_TEST_PRESETS:-release}; do
  echo "== test: preset $preset" >&2
  ./tools/build.sh "$preset"
  ctest --preset "$preset" -j "$(nproc)"
done
