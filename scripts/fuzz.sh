#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (preset "fuzz", build-fuzz/) and runs each for a bounded
# time (FUZZ_SECONDS, default 30), starting from its committed seed corpus if it has one.
# Exits non-zero if any fuzzer finds a crash, leak or timeout (the reproducer is kept in build-fuzz/).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
seconds="${FUZZ_SECONDS:-30}"
cmake --preset fuzz >/dev/null
# Every libFuzzer target is named *fuzz* (pointing_add_fuzzer).
mapfile -t targets < <(cmake --build build-fuzz --target help | sed -n 's/^\([a-z0-9_]*fuzz[a-z0-9_]*\): .*/\1/p' | sort -u)
if [ ${#targets[@]} -eq 0 ]; then
  echo "fuzz: no fuzz targets defined"
  exit 0
fi
cmake --build build-fuzz --target "${targets[@]}" --parallel "$(nproc)"
status=0
for t in "${targets[@]}"; do
  corpus="build-fuzz/corpus/$t"
  mkdir -p "$corpus"
  seeds=()
  # A target's seed corpus is the corpus/ folder next to its CMakeLists.txt, when it has one.
  src_dir=$(grep -l "NAME $t" tests/*/CMakeLists.txt tests/*/*/CMakeLists.txt 2>/dev/null | head -n 1 | xargs -r dirname)
  for d in "$src_dir"/corpus "$src_dir"/corpus_*; do [ -n "$src_dir" ] && [ -d "$d" ] && seeds+=("$d"); done
  echo "fuzz: $t for ${seconds}s"
  if ! (cd build-fuzz && "./bin/$t" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=1024 \
        -print_final_stats=1 "corpus/$t" "${seeds[@]/#/$here/}" 2>&1 | tail -n 12); then
    echo "fuzz: $t FAILED"
    status=1
  fi
done
exit $status
