#!/usr/bin/env bash
# Fuzz the loaders and the controller with libFuzzer + ASan + UBSan.
#
#   scripts/fuzz.sh                 every harness for 1,000,000 runs (on demand)
#   scripts/fuzz.sh --ci            every harness for a bounded run (CI), ~10 min in all
#   scripts/fuzz.sh --time 3600     every harness for an hour
#   scripts/fuzz.sh --runs 5000000 gait_fuzz_bvh    one harness, longer
#   scripts/fuzz.sh --jobs 2 gait_fuzz_controller   1,000,000 runs on 2 cores
#   scripts/fuzz.sh --catalogue     rewrite docs/fuzz-findings.md from gait_error_catalogue
#
# Options: --runs N | --time SECONDS   per harness (default --runs 1000000)
#          --ci                        bounded mode: CI_RUNS runs each (below)
#          --parallel P                harnesses run P at a time (default 1)
#          --jobs J                    each harness's runs split over J worker
#                                      processes (default 1; --runs only)
#          --no-build                  use the build as it is
# Harnesses: gait_fuzz_bvh gait_fuzz_gltf gait_fuzz_gltf_files (import_gltf
#            from a folder: the file-access oracle) gait_fuzz_path_json (the
#            path file of gait follow) gait_fuzz_asset gait_fuzz_controller
#            (the C API) gait_fuzz_controller_cpp (the same inputs, C++ API)
#
# The build is $GAIT_FUZZ_BUILD_DIR (default build/fuzz: clang-14 with
# -fsanitize=fuzzer-no-link,address,undefined on the whole SDK, so coverage
# guides the fuzzer through it; only the harnesses and what they link are
# built). Each harness keeps a working corpus
# in <build>/fuzz_corpus/<harness> (grows across runs; never in the repo),
# seeded from <build>/tests/fuzz/seeds/ (written by the build from
# ../shared/data and generated files). A crash leaves its input in
# <build>/fuzz_artifacts/<harness>/ and makes this script exit 1; replay it
# with <build>/tests/fuzz/<harness> <file>.
#
# Runs under nice, one process per harness (-jobs=1; --jobs J for more), so
# it can share the machine. Prints the executions each harness ran (summed
# over its workers).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${GAIT_FUZZ_BUILD_DIR:-$ROOT/build/fuzz}
CC_BIN=${GAIT_FUZZ_CC:-clang-14}
CXX_BIN=${GAIT_FUZZ_CXX:-clang++-14}
ALL_HARNESSES=(gait_fuzz_bvh gait_fuzz_gltf gait_fuzz_gltf_files gait_fuzz_path_json
               gait_fuzz_asset gait_fuzz_controller gait_fuzz_controller_cpp)
# Bounded CI runs per harness, chosen so that together they take about 10
# minutes on a busy 2-core machine (docs/performance.md gives the times).
declare -A CI_RUNS=([gait_fuzz_bvh]=200000 [gait_fuzz_gltf]=60000 [gait_fuzz_gltf_files]=20000
                    [gait_fuzz_path_json]=100000 [gait_fuzz_asset]=100000
                    [gait_fuzz_controller]=20000 [gait_fuzz_controller_cpp]=10000)
# Input size limits (bytes): big enough for the largest generated seed of
# each kind, small enough to keep executions fast. Larger seeds (the shared
# files) are cut to this size by libFuzzer.
declare -A MAX_LEN=([gait_fuzz_bvh]=16384 [gait_fuzz_gltf]=32768 [gait_fuzz_gltf_files]=4096
                    [gait_fuzz_path_json]=8192 [gait_fuzz_asset]=20000
                    [gait_fuzz_controller]=600 [gait_fuzz_controller_cpp]=600)
declare -A DICT=([gait_fuzz_bvh]=tests/fuzz/bvh.dict [gait_fuzz_gltf]=tests/fuzz/gltf.dict
                 [gait_fuzz_gltf_files]=tests/fuzz/gltf_files.dict
                 [gait_fuzz_path_json]=tests/fuzz/path_json.dict)
declare -A SEEDS=([gait_fuzz_bvh]=bvh [gait_fuzz_gltf]=gltf [gait_fuzz_gltf_files]=gltf_files
                  [gait_fuzz_path_json]=path_json [gait_fuzz_asset]=asset
                  [gait_fuzz_controller]=controller [gait_fuzz_controller_cpp]=controller)

mode=runs
amount=1000000
parallel=1
jobs=1
build=1
catalogue=0
harnesses=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --ci) mode=ci ;;
    --runs) mode=runs; amount=$2; shift ;;
    --time) mode=time; amount=$2; shift ;;
    --parallel) parallel=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --no-build) build=0 ;;
    --catalogue) catalogue=1 ;;
    -h|--help) sed -n '2,28p' "$0"; exit 0 ;;
    gait_fuzz_*) harnesses+=("$1") ;;
    *) echo "fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ ${#harnesses[@]} -eq 0 ]] && harnesses=("${ALL_HARNESSES[@]}")
if ! [[ $jobs =~ ^[1-9][0-9]*$ ]]; then echo "fuzz.sh: --jobs must be a positive integer" >&2; exit 2; fi
if [[ $jobs -gt 1 && $mode != runs ]]; then echo "fuzz.sh: --jobs goes with --runs" >&2; exit 2; fi

configure() {
  if [[ ! -f $BUILD/CMakeCache.txt ]]; then
    CC=$CC_BIN CXX=$CXX_BIN cmake -S "$ROOT" -B "$BUILD" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
      -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" -DCMAKE_C_FLAGS="-fsanitize=fuzzer-no-link" \
      -DGAIT_SANITIZE=ON -DGAIT_BUILD_FUZZERS=ON \
      -DGAIT_BUILD_BENCHMARKS=OFF -DGAIT_BUILD_SAMPLES=OFF >/dev/null
  else
    cmake "$BUILD" >/dev/null  # pick up new source files
  fi
}

if [[ $catalogue -eq 1 ]]; then
  configure
  nice -n 10 cmake --build "$BUILD" --target gait_error_catalogue -j2
  "$BUILD/tests/fuzz/gait_error_catalogue" > docs/fuzz-findings.md
  echo "wrote docs/fuzz-findings.md"
  exit 0
fi

if [[ $build -eq 1 ]]; then
  configure
  nice -n 10 cmake --build "$BUILD" -j2 --target gait_fuzz_seeds "${harnesses[@]}"
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

run_one() {
  local h=$1 limit
  case $mode in
    ci) limit="-runs=${CI_RUNS[$h]}" ;;
    runs) limit="-runs=$(((amount + jobs - 1) / jobs))" ;;  # per worker
    time) limit="-max_total_time=$amount" ;;
  esac
  local corpus=$BUILD/fuzz_corpus/$h artifacts=$BUILD/fuzz_artifacts/$h/
  local logs=$BUILD/fuzz_logs/$h
  rm -rf "$logs"
  mkdir -p "$corpus" "$artifacts" "$logs"
  local args=("$limit" -jobs="$jobs" -workers="$jobs" -max_len="${MAX_LEN[$h]}" -timeout=20 -rss_limit_mb=2560
              -print_final_stats=1 -artifact_prefix="$artifacts")
  [[ -n ${DICT[$h]:-} ]] && args+=(-dict="$ROOT/${DICT[$h]}")
  local start=$SECONDS rc=0
  # With -jobs=J libFuzzer runs J worker processes whose output goes to
  # fuzz-0.log .. fuzz-<J-1>.log in the working directory: run in the
  # harness's log directory.
  ( cd "$logs" &&
    nice -n 10 "$BUILD/tests/fuzz/$h" "${args[@]}" "$corpus" "$BUILD/tests/fuzz/seeds/${SEEDS[$h]}" \
      >"$logs/driver.log" 2>&1 ) || rc=$?
  # A crash in the worker shows in its log even if the driver exits 0.
  local report='ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer)|runtime error:|FUZZ ORACLE FAILED|SUMMARY: '
  if grep -qE "$report" "$logs"/*.log; then
    [[ $rc -eq 0 ]] && rc=1
  fi
  # The worker's log (the driver's repeats it); without -jobs, the driver's.
  local execs stats=("$logs"/fuzz-*.log)
  [[ -f ${stats[0]} ]] || stats=("$logs/driver.log")
  execs=$(grep -ho 'stat::number_of_executed_units: *[0-9]*' "${stats[@]}" |
          awk '{s += $2} END {print s + 0}')
  # On a failure, name the log(s) with the report (any worker's).
  local line bad
  bad=$(grep -lE "$report" "$logs"/*.log | tr '\n' ' ' || true)
  line=$(printf '%-22s %10s runs  %6ss  %s' "$h" "$execs" "$((SECONDS - start))" \
         "$([[ $rc -eq 0 ]] && echo ok || echo "FAILED (see ${bad:-$logs/driver.log})")")
  echo "$line"
  echo "$line" >"$logs/summary"
  echo "$rc" >"$logs/rc"
}

case $mode in
  ci) echo "fuzzing (bounded CI runs) in $BUILD" ;;
  runs) echo "fuzzing ($amount runs each, over $jobs worker(s)) in $BUILD" ;;
  time) echo "fuzzing (${amount}s each) in $BUILD" ;;
esac
for h in "${harnesses[@]}"; do
  run_one "$h" &
  while [[ $(jobs -rp | wc -l) -ge $parallel ]]; do wait -n || true; done
done
wait
failed=0
for h in "${harnesses[@]}"; do
  [[ $(cat "$BUILD/fuzz_logs/$h/rc" 2>/dev/null || echo 1) == 0 ]] || failed=1
done
# Any crash, timeout or leak input left behind fails the run.
if compgen -G "$BUILD/fuzz_artifacts/*/*" >/dev/null; then
  echo "inputs that crashed, timed out or leaked (replay: <build>/tests/fuzz/<harness> FILE):" >&2
  ls -l "$BUILD"/fuzz_artifacts/*/* >&2
  failed=1
fi
exit $failed
