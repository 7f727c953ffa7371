#!/usr/bin/env bash
# The README's test command, and CI's (.ci/run). In order:
#   1. sets up (scripts/setup.sh), configures and builds build/, and runs every test (ctest);
#   2. the unit and integration tests under ASan+UBSan and the threaded ones under TSan
#      (scripts/sanitize.sh; build-asan/, build-tsan/) — POINTING_SKIP_SANITIZE=1 skips it;
#   3. the arm64 cross build, its unit tests under qemu-user, one pipeline tick emulated beside
#      native, and the arm64 package (scripts/cross-arm64.sh; build-arm64/) —
#      POINTING_SKIP_ARM64=1 skips it, and set-up then skips the arm64 packages too;
#   4. each libFuzzer target for a bounded time (scripts/fuzz.sh; FUZZ_SECONDS, default 20) —
#      POINTING_SKIP_FUZZ=1 skips it.
# Any failure stops the run with a non-zero status. docs/PLATFORM.md ("CI") gives each step's
# subset and time.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
step() { echo "test: $1 took $(( $(date +%s) - $2 )) s"; }
t=$(date +%s)
bash scripts/build.sh
build_dir="${POINTING_BUILD_DIR:-build}"
ctest --test-dir "$build_dir" --output-on-failure --timeout 600 -j "$(nproc)"
step "build and ctest" "$t"
if [ "${POINTING_SKIP_SANITIZE:-0}" != 1 ]; then
  t=$(date +%s)
  bash scripts/sanitize.sh all
  step "sanitizers" "$t"
fi
if [ "${POINTING_SKIP_ARM64:-0}" != 1 ]; then
  t=$(date +%s)
  bash scripts/cross-arm64.sh
  step "arm64" "$t"
fi
if [ "${POINTING_SKIP_FUZZ:-0}" != 1 ]; then
  t=$(date +%s)
  FUZZ_SECONDS="${FUZZ_SECONDS:-20}" bash scripts/fuzz.sh
  step "fuzzers" "$t"
fi
