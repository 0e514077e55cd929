#!/usr/bin/env bash
# Instructions per controller tick (30-joint walker), counted by callgrind:
# the 3,000 ticks of BM_ControllerTickFixed (tests/bench/runtime_bench.cpp),
# inside gait::Controller::tick only. A count, not a time: it is the same on
# any x86-64 machine for the same build, so it judges a change to the tick
# where wall-clock benchmarks on a shared machine are noisy (docs/performance.md).
#
#   scripts/tick_instructions.sh [BUILD_DIR]     default build/default
#
# Needs valgrind (Debian package valgrind) and the benchmark binary
# (cmake --build --preset default --target gait_bench).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build/default}
BENCH=$BUILD/tests/bench/gait_bench
[[ -x $BENCH ]] || { echo "tick_instructions.sh: $BENCH not found; build the gait_bench target first" >&2; exit 1; }
command -v valgrind > /dev/null || { echo "tick_instructions.sh: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect='gait::Controller::tick*' \
  "$BENCH" --benchmark_filter='^BM_ControllerTickFixed' > /dev/null 2>&1
total=$(sed -n 's/^summary: //p' "$out")
[[ -n $total ]] || { echo "tick_instructions.sh: no callgrind summary in $out" >&2; exit 1; }
echo "$total instructions in 3000 ticks: $((total / 3000)) per tick"
