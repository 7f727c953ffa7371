#!/usr/bin/env bash
# Sets up, configures, builds and runs every test (ctest), then runs each libFuzzer target for a
# bounded time (scripts/fuzz.sh; FUZZ_SECONDS, default 20; POINTING_SKIP_FUZZ=1 skips it).
# The README's test command.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/build.sh
build_dir="${POINTING_BUILD_DIR:-build}"
ctest --test-dir "$build_dir" --output-on-failure --timeout 600 -j "$(nproc)"
if [ "${POINTING_SKIP_FUZZ:-0}" != 1 ]; then
  FUZZ_SECONDS="${FUZZ_SECONDS:-20}" bash scripts/fuzz.sh
fi
