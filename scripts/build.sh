#!/usr/bin/env bash
# Configures and builds a Release tree into build/ (programs in build/bin/). Idempotent.
# Extra arguments go to the CMake configure step, e.g. -DPOINTING_BUILD_FUZZERS=ON.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
build_dir="${POINTING_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" --parallel "$(nproc)"
