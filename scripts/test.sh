#!/usr/bin/env bash
# The whole test suite: set up and build (warnings are errors), then
#   1. one clang tree with ASan+UBSan and libFuzzer's coverage: the unit tests and the fuzzers;
#      the TSan build of the threaded units,
#   2. a short libFuzzer run of each parser: worlds, ARCOS, NXT, MJPEG, MCAP, ARFF/CSV
#      and controller profiles,
#   3. every test of the Release build under ctest: end-to-end (the ROS 1 node's too: the test
#      set-up builds it), the Weka oracle, the ROS messages and the clang-format check. The
#      modules' unit tests run once, in step 1: the Release tree does not build them
#      (SONARVISION_UNIT_TESTS=OFF; `cmake -B build -DSONARVISION_UNIT_TESTS=ON` puts them back).
set -euo pipefail
cd "$(dirname "$0")/.."
SONARVISION_WERROR=ON SONARVISION_ROS=ON SONARVISION_UNIT_TESTS=OFF bash scripts/setup.sh
jobs=$(nproc)

# A single-node Slurm cluster (tests/slurm/slurm_test.sh starts munged, slurmctld, slurmd).
slurm_missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || slurm_missing+=("$p")
done
if [ ${#slurm_missing[@]} -gt 0 ]; then
  echo "setup: installing ${slurm_missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${slurm_missing[@]}"
fi

# Foxglove's own MCAP reader (@mcap/core, from npm) reads back every log the tests write, and
# @foxglove/rosmsg2-serialization and @foxglove/schemas (with ajv) decode and validate them.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "setup: installing nodejs npm"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nodejs npm
fi
missing=0
for pkg in @mcap/core @mcap/support @foxglove/rosmsg @foxglove/rosmsg2-serialization @foxglove/schemas ajv; do
  [ -d "tests/mcap/node_modules/$pkg" ] || missing=1
done
if [ "$missing" = 1 ]; then
  (cd tests/mcap && npm install --no-audit --no-fund --loglevel=error)
fi
# Foxglove's WebSocket client (@foxglove/ws-protocol on ws) watches the live view.
for pkg in @foxglove/ws-protocol ws; do
  [ -d "tests/foxglove/node_modules/$pkg" ] || (cd tests/foxglove && npm install --no-audit --no-fund --loglevel=error)
done

# The sanitizer and fuzz trees: -O1 with line tables only (-g1), what sanitizer reports need;
# -O2 with full debug info compiled about four times slower here for the same findings.
san_flags=(-DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -g1")

echo "== sanitizer and fuzz build (clang, ASan + UBSan, libFuzzer): the unit tests and the fuzzers"
cmake -S . -B build-asan -G Ninja "${san_flags[@]}" -DCMAKE_CXX_COMPILER=clang++ \
  -DSONARVISION_SANITIZE=address -DSONARVISION_FUZZ=ON \
  -DSONARVISION_BUILD_BENCHMARKS=OFF -DSONARVISION_BUILD_APPS=OFF -DSONARVISION_WERROR=ON >/dev/null
cmake --build build-asan -j "$jobs"

# The TSan tree compiles every file alone (no unity batches): a file that builds only on an
# include of a batch-mate's fails here.
echo "== thread sanitizer build (the threaded units)"
cmake -S . -B build-tsan -G Ninja "${san_flags[@]}" -DSONARVISION_SANITIZE=thread -DSONARVISION_UNITY_BUILD=OFF \
  -DSONARVISION_BUILD_TESTS=ON -DSONARVISION_BUILD_BENCHMARKS=OFF -DSONARVISION_BUILD_APPS=OFF \
  -DSONARVISION_WERROR=ON >/dev/null
cmake --build build-tsan -j "$jobs" --target core_parallel_test fusion_mailbox_test fusion_realtime_test nav_realtime_run_test nav_sim_robot_test log_run_log_test eval_experiment_test \
  drivers_pioneer_test drivers_mjpeg_test sim_server_nxt_brick_test sim_server_arcos_server_test

# A short run of each parser fuzzer (scripts/fuzz_long.sh runs them for longer), as many at a
# time as there are cores: each is one process on one core for its own seconds.
fuzz() {  # target seconds [seed corpus]
  local corpus
  corpus=$(mktemp -d)
  ./build-asan/fuzz/"$1" -max_total_time="$2" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
    "$corpus" ${3:+"$3"} > "$corpus.log" 2>&1 || { tail -n 40 "$corpus.log"; exit 1; }
  echo "$1: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$corpus.log" | grep -o '[0-9]*$') executions in $2 s, no finding"
  rm -rf "$corpus" "$corpus.log"
}
fuzzing=0
fuzz_next() {  # as fuzz, once a core is free; the first failure ends the script
  if [ "$fuzzing" -ge "$jobs" ]; then
    wait -n || exit 1
    fuzzing=$((fuzzing - 1))
  fi
  fuzz "$@" &
  fuzzing=$((fuzzing + 1))
}
arff_seeds=$(bash scripts/fuzz_seeds.sh arff)
fuzz_next world_parser_fuzz "${SV_FUZZ_SECONDS:-10}" fuzz/corpus/world
fuzz_next arff_fuzz "${SV_ARFF_FUZZ_SECONDS:-8}" "$arff_seeds"
fuzz_next profile_fuzz "${SV_PROFILE_FUZZ_SECONDS:-8}" data/profiles
fuzz_next arcos_fuzz "${SV_ARCOS_FUZZ_SECONDS:-6}"
fuzz_next mcap_fuzz "${SV_MCAP_FUZZ_SECONDS:-6}" fuzz/corpus/mcap
fuzz_next aria_map_fuzz "${SV_ARIA_FUZZ_SECONDS:-4}" fuzz/corpus/aria
fuzz_next nxt_fuzz "${SV_NXT_FUZZ_SECONDS:-4}"
fuzz_next mjpeg_fuzz "${SV_MJPEG_FUZZ_SECONDS:-4}"
fuzz_next robot_params_fuzz "${SV_ROBOT_PARAMS_FUZZ_SECONDS:-4}" data/robots
fuzz_next foxglove_fuzz "${SV_FOXGLOVE_FUZZ_SECONDS:-4}" fuzz/corpus/foxglove
while [ "$fuzzing" -gt 0 ]; do
  wait -n || exit 1
  fuzzing=$((fuzzing - 1))
done
rm -rf "$arff_seeds"

echo "== unit tests under ASan + UBSan"
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions="$PWD/scripts/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -L unit --output-on-failure -j "$jobs"

# Most of them wait on sockets and clocks: as many at a time as there are cores.
echo "== threaded unit tests under TSan"
TSAN_OPTIONS=halt_on_error=1:suppressions=$PWD/scripts/tsan.supp ctest --test-dir build-tsan -R 'core_parallel_test|fusion_mailbox_test|fusion_realtime_test|nav_realtime_run_test|nav_sim_robot_test|log_run_log_test|eval_experiment_test|drivers_pioneer_test|drivers_mjpeg_test|sim_server_nxt_brick_test|sim_server_arcos_server_test' \
  --output-on-failure -j "$jobs"

echo "== all tests (Release)"
# The Slurm test mostly waits on its cluster: it runs beside the others, not in one of their
# slots, and its output follows theirs.
slurm_log=$(mktemp)
ctest --test-dir build -R '^slurm_cluster$' --output-on-failure > "$slurm_log" 2>&1 &
slurm_pid=$!
status=0
ctest --test-dir build -E '^slurm_cluster$' --output-on-failure -j "$jobs" || status=$?
slurm_status=0
wait "$slurm_pid" || slurm_status=$?
cat "$slurm_log"
rm -f "$slurm_log"
[ "$status" = 0 ] && [ "$slurm_status" = 0 ]
