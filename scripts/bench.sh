#!/usr/bin/env bash
# Runs the bench (tests/bench/README.md): the real pointingd flies the simulated payload through fake
# devices, once with our algorithms and once with the paper's, on the same seed; prints the report
# table and, as the last line, the report as one JSON object (a list when several scenarios ran).
#
# usage: scripts/bench.sh [--scenario NAME[,NAME...]] [--duration S] [--seed N] [--out DIR] [--daemon PATH]
# No arguments: a short float + turbulent pair, ours and paper, 10 s windows each, after each side's
# pre-flight magnetometer calibration (~20 s; ≈ 2 min in total).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${POINTING_BUILD_DIR:-$here/build}"

scenario="float,turbulent"
duration=""
seed=1
out=""
daemon=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scenario) scenario="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --daemon) daemon="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
# Default pair: 4 daemon runs (2 scenarios × ours/paper) of ~20 s calibration + 10 s window ≈ 2 min.
if [[ -z "$duration" && "$scenario" == "float,turbulent" ]]; then duration=10; fi
if [[ -z "$out" ]]; then out="$(mktemp -d "${TMPDIR:-/tmp}/bench.XXXXXX")"; fi

if [[ ! -x "$build_dir/bin/pointing-bench" || ! -x "$build_dir/bin/pointingd" ]]; then
  echo "bench.sh: building into $build_dir ..." >&2
  POINTING_BUILD_DIR="$build_dir" bash "$here/scripts/build.sh" >&2
fi

args=(--scenario "$scenario" --seed "$seed" --out "$out")
if [[ -n "$duration" ]]; then args+=(--duration "$duration"); fi
if [[ -n "$daemon" ]]; then args+=(--daemon "$daemon"); fi
echo "bench.sh: output in $out" >&2
exec "$build_dir/bin/pointing-bench" "${args[@]}"
