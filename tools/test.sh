#!/usr/bin/env bash
# Sets up, builds and runs every test with ctest: the release build, then the
# AddressSanitizer + UndefinedBehaviorSanitizer build (CI runs exactly this;
# ~38 minutes on 2 cores, within CI's 45). HPS_TEST_PRESETS chooses other
# presets, e.g. "release" alone for a quick run or "release asan tsan".
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/setup.sh
for preset in ${HPS_TEST_PRESETS:-release asan}; do
  echo "== test: preset $preset" >&2
  ./tools/build.sh "$preset"
  ctest --preset "$preset" -j "$(nproc)"
done
