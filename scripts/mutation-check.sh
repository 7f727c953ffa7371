#!/usr/bin/env bash
# The fault campaign's mutation check: a fault whose recovery is removed from the daemon must fail
# the campaign, or the campaign does not test that recovery. For each entry of
# tests/bench/faults/mutations.toml this builds a daemon with that one recovery removed (in a
# scratch worktree of HEAD, so the working tree is never touched), flies that fault with it and
# with the real daemon, and prints one line per fault, then one JSON list
# [{"fault", "removes", "real_pass", "mutated_pass", "caught"}...]. Exits 0 when every mutation was
# caught (the real daemon passes, the mutated one fails).
#
# usage: scripts/mutation-check.sh [--only FAULT[,FAULT...]] [--out DIR]
# Needs a built tree (scripts/build.sh); POINTING_BUILD_DIR picks it (default build/). Each fault
# is one campaign flight per daemon (about half a minute each) plus an incremental build.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${POINTING_BUILD_DIR:-$here/build}"
only=""
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --only) only="${2:?--only needs a value}"; shift 2 ;;
    --out) out="${2:?--out needs a value}"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "mutation-check.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
campaign="$build_dir/bin/pointing-fault-campaign"
if [[ ! -x "$campaign" || ! -x "$build_dir/bin/pointingd" ]]; then
  echo "mutation-check.sh: no built tree in $build_dir (run scripts/build.sh)" >&2
  exit 2
fi
out="${out:-$(mktemp -d /tmp/mutation-check.XXXXXX)}"
mkdir -p "$out"
tree="$out/tree"
git -C "$here" worktree add --detach --force "$tree" HEAD >/dev/null
cleanup() { git -C "$here" worktree remove --force "$tree" >/dev/null 2>&1 || true; }
trap cleanup EXIT
cmake -S "$tree" -B "$out/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER_LAUNCHER="$(command -v ccache || true)" >"$out/configure.log"
echo "mutation-check.sh: output in $out" >&2
# Not exec: the EXIT trap must remove the scratch worktree afterwards.
python3 "$here/scripts/mutation_check.py" --source "$here" --tree "$tree" --tree-build "$out/build" \
  --campaign "$campaign" --daemon "$build_dir/bin/pointingd" --out "$out" --only "$only"
