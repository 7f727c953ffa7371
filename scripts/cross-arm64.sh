#!/usr/bin/env bash
# Cross-builds pointingd for the Pi (arm64) with Debian's multiarch toolchain, runs the arm64 unit
# tests under qemu-user, and builds the arm64 Debian package (build-arm64/pointingd_*_arm64.deb).
#
# scripts/setup.sh installs what it needs (idempotent): the arm64 architecture,
# crossbuild-essential-arm64, qemu-user-static and the :arm64 development packages of every
# library the daemon links (docs/PLATFORM.md §8).
#
# The tests run under qemu-user (ARM64_TESTS below) are the flight code's units whose results could
# differ on an AArch64 core: the lock-free queues and seqlock (weaker memory ordering than x86), the
# parsers and codecs (char signedness, alignment), the I2C drivers' register arithmetic, the sky,
# the estimator and the controller (floating point: fused multiply-add). Left out, all run natively
# and under the sanitizers: tests that start other programs by path (this machine has no binfmt_misc
# to run arm64 programs that way: daemon_tests, gps_source_tests, telemetry_crash_tests), the device
# stack with its fakes and the simulated world (the longest builds, and no arithmetic of their own
# that the units above do not cover).
# POINTING_ARM64_BUILD_DIR (default build-arm64) picks the build directory.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
build_dir="${POINTING_ARM64_BUILD_DIR:-build-arm64}"

# The toolchain, qemu-user and the :arm64 libraries (idempotent; see scripts/setup.sh).
POINTING_SKIP_ARM64=0 bash scripts/setup.sh

ARM64_TESTS=(common_tests config_tests i2c_tests servo_codec_test gps_nmea_tests starcam_tests sky_tests
             estimate_tests control_tests telemetry_format_tests)
source scripts/gtest-entries.sh
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
start_s=$(date +%s)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$here/cmake/aarch64-linux-gnu.cmake" "${launcher[@]}" \
  -DCMAKE_SKIP_INSTALL_ALL_DEPENDENCY=ON \
  -DCMAKE_CROSSCOMPILING_EMULATOR="qemu-aarch64-static;-L;/" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
targets=(pointingd pointingctl man_pages app_bench)
all_tests="$(gtest_entries "$build_dir")"
present=()
for t in "${ARM64_TESTS[@]}"; do
  if grep -qx "$t" <<<"$all_tests"; then present+=("$t"); else echo "cross-arm64: no test $t; skipped"; fi
done
targets+=("${present[@]}")
echo "cross-arm64: ${#present[@]} test programs: ${present[*]}"
cmake --build "$build_dir" --parallel "$(nproc)" --target "${targets[@]}"
build_s=$(( $(date +%s) - start_s ))

for b in pointingd pointingctl; do
  machine="$(readelf -h "$build_dir/bin/$b" | sed -n 's/^ *Machine: *//p')"
  [ "$machine" = AArch64 ] || { echo "cross-arm64: $b is $machine, not AArch64" >&2; exit 1; }
done
echo "cross-arm64: pointingd and pointingctl are AArch64 ELF; built in ${build_s} s"

# The unit tests, each under qemu-user (CMAKE_CROSSCOMPILING_EMULATOR, cmake/aarch64-linux-gnu.cmake;
# given on the command line too, so a build directory configured before keeps no older one).
regex="^($(IFS='|'; echo "${present[*]}"))\$"
test_start_s=$(date +%s)
ctest --test-dir "$build_dir" --output-on-failure --timeout 600 -j "$(nproc)" -R "$regex" \
  | tee "$build_dir/ctest-arm64.log"
echo "cross-arm64: tests ran in $(( $(date +%s) - test_start_s )) s under qemu-user"

# One pipeline tick under emulation, beside the same benchmark built natively when there is one.
bench_filter='BM_PipelineTick(Ours|Paper)$'
emulator=(qemu-aarch64-static -L /)
echo "cross-arm64: one pipeline tick (Google Benchmark, real time per iteration):"
"${emulator[@]}" "$build_dir/bin/app_bench" --benchmark_filter="$bench_filter" --benchmark_min_time=0.2 \
  2>/dev/null | grep BM_ | sed 's/^/  arm64 under qemu-user: /'
if [ -x "${POINTING_BUILD_DIR:-build}/bin/app_bench" ]; then
  "${POINTING_BUILD_DIR:-build}/bin/app_bench" --benchmark_filter="$bench_filter" --benchmark_min_time=0.2 \
    2>/dev/null | grep BM_ | sed 's/^/  native:                /'
fi

# The arm64 package: Depends from the arm64 libraries (dpkg-shlibdeps reads their :arm64 symbols).
(cd "$build_dir" && cpack -G DEB >cpack.log 2>&1) || { cat "$build_dir/cpack.log"; exit 1; }
deb="$(ls "$build_dir"/pointingd_*_arm64.deb)"
echo "cross-arm64: package $deb"
dpkg-deb -f "$deb" Package Version Architecture Depends | sed 's/^/  /'
[ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ] || { echo "cross-arm64: package is not arm64" >&2; exit 1; }
echo "cross-arm64: done in $(( $(date +%s) - start_s )) s"
