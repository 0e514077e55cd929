#!/usr/bin/env bash
# Sanitizer builds of the test suite.
#
#   scripts/sanitizers.sh asan   ASan + UBSan build, every ctest test (unit,
#                                integration, C API, fuzz seed replays and the
#                                docs/fuzz-findings.md check)
#   scripts/sanitizers.sh tsan   ThreadSanitizer build, the multi-threaded
#                                tests: names matching $TSAN_TESTS (threads,
#                                concurrency, the bake; see below) and tests
#                                labelled "threads"
#   scripts/sanitizers.sh        both, asan first
#
# Builds: $GAIT_ASAN_BUILD_DIR (default build/sanitize-asan) and
# $GAIT_TSAN_BUILD_DIR (default build/sanitize-tsan), with GCC (the default
# compiler; clang's static sanitizer runtimes cannot link the C API's
# libgait_c.so, which is linked with --no-undefined), -O1 -g with asserts
# on, benchmarks and samples off. The ASan build also builds the fuzz
# harnesses in replay mode (-DGAIT_BUILD_FUZZERS=ON): ctest replays their
# seed corpora under ASan+UBSan and checks docs/fuzz-findings.md. The libFuzzer
# runs themselves are scripts/fuzz.sh (clang). Any sanitizer report fails
# the test it happens in (halt_on_error / abort_on_error), so ctest goes red.
# Prints how long each phase took.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
ASAN_BUILD=${GAIT_ASAN_BUILD_DIR:-$ROOT/build/sanitize-asan}
TSAN_BUILD=${GAIT_TSAN_BUILD_DIR:-$ROOT/build/sanitize-tsan}
CC_BIN=${GAIT_SAN_CC:-gcc}
CXX_BIN=${GAIT_SAN_CXX:-g++}
JOBS=${GAIT_SAN_JOBS:-2}
# The multi-threaded tests: names with thread/concurrent/parallel/bake, the
# C API's threads test, the bake determinism test (threads vs one thread),
# and the Controller tests, each of which bakes on every core.
TSAN_TESTS=${TSAN_TESTS:-'[Tt]hread|Concurrent|Parallel|[Bb]ake|Deterministic|^Controller\.'}

what=${1:-all}
case $what in asan|tsan|all) ;; *) echo "usage: $0 [asan|tsan|all]" >&2; exit 2 ;; esac

phase_start=0
phase() { phase_start=$SECONDS; echo "== $*"; }
took() { echo "== done in $((SECONDS - phase_start)) s"; }

common=(-DCMAKE_BUILD_TYPE=RelWithDebInfo
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g"
        -DGAIT_BUILD_BENCHMARKS=OFF -DGAIT_BUILD_SAMPLES=OFF)

run_asan() {
  phase "ASan+UBSan: configure and build ($ASAN_BUILD)"
  CC=$CC_BIN CXX=$CXX_BIN cmake -S "$ROOT" -B "$ASAN_BUILD" "${common[@]}" \
    -DGAIT_SANITIZE=ON -DGAIT_BUILD_FUZZERS=ON >/dev/null
  cmake --build "$ASAN_BUILD" -j"$JOBS"
  took
  phase "ASan+UBSan: ctest (all tests)"
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    ctest --test-dir "$ASAN_BUILD" -j"$JOBS" --output-on-failure --timeout 1800
  took
}

run_tsan() {
  phase "TSan: configure and build ($TSAN_BUILD)"
  CC=$CC_BIN CXX=$CXX_BIN cmake -S "$ROOT" -B "$TSAN_BUILD" "${common[@]}" \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
    -DCMAKE_C_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
    -DGAIT_SANITIZE=OFF -DGAIT_BUILD_FUZZERS=OFF >/dev/null
  cmake --build "$TSAN_BUILD" -j"$JOBS"
  took
  phase "TSan: ctest -R '$TSAN_TESTS', then -L threads"
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
  local listed
  listed=$(ctest --test-dir "$TSAN_BUILD" -N -R "$TSAN_TESTS" | sed -n 's/^Total Tests: //p')
  if [[ ${listed:-0} -eq 0 ]]; then
    echo "no test matches '$TSAN_TESTS'" >&2
    exit 1
  fi
  ctest --test-dir "$TSAN_BUILD" -j"$JOBS" --output-on-failure --timeout 1800 -R "$TSAN_TESTS"
  # Tests labelled "threads" that the names above did not catch.
  ctest --test-dir "$TSAN_BUILD" -j"$JOBS" --output-on-failure --timeout 1800 -L threads \
    -E "$TSAN_TESTS" --no-tests=ignore
  took
}

total=$SECONDS
[[ $what == asan || $what == all ]] && run_asan
[[ $what == tsan || $what == all ]] && run_tsan
echo "== sanitizers ($what) green in $((SECONDS - total)) s"
