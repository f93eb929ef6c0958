#!/usr/bin/env bash
# Sets up, builds and runs every test with ctest. By default it runs the
# release build and the AddressSanitizer+UBSan build; set HPS_TEST_PRESETS
# (e.g. "release" or "release asan tsan") to choose.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/setup.sh
for preset in ${HPS_TEST_PRESETS:-release asan}; do
  echo "== test: preset $preset" >&2
  ./tools/build.sh "$preset"
  ctest --preset "$preset" -j "$(nproc)"
done
