#!/usr/bin/env bash
# Sets up, configures, builds and runs every test (ctest). The README's test command.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/build.sh
build_dir="${POINTING_BUILD_DIR:-build}"
ctest --test-dir "$build_dir" --output-on-failure --timeout 600 -j "$(nproc)"
