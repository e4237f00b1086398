#!/usr/bin/env bash
# The parser fuzzers for longer than the test command runs them: SECONDS each (default 300).
# Prints executions and findings per target; a finding leaves its crash file in build-fuzz/.
# Usage: bash scripts/fuzz_long.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-300}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DSONARVISION_FUZZ=ON -DSONARVISION_BUILD_TESTS=OFF -DSONARVISION_BUILD_APPS=OFF \
  -DSONARVISION_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz --target world_parser_fuzz arcos_fuzz nxt_fuzz mjpeg_fuzz mcap_fuzz \
  arff_fuzz profile_fuzz
arff_seeds=$(bash scripts/fuzz_seeds.sh arff)
trap 'rm -rf "$arff_seeds"' EXIT
for t in world_parser_fuzz arcos_fuzz nxt_fuzz mjpeg_fuzz mcap_fuzz arff_fuzz profile_fuzz; do
  corpus=$(mktemp -d)
  seed=""
  [ "$t" = world_parser_fuzz ] && seed=fuzz/corpus/world
  [ "$t" = mcap_fuzz ] && seed=fuzz/corpus/mcap
  [ "$t" = profile_fuzz ] && seed=data/profiles
  status=0
  (cd build-fuzz && ./fuzz/"$t" -max_total_time="$secs" -timeout=5 -rss_limit_mb=2048 \
    -print_final_stats=1 "$corpus" ${seed:+"../$seed"} \
    $([ "$t" = arff_fuzz ] && echo "$arff_seeds")) > "$corpus.log" 2>&1 || status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$corpus.log" | grep -o '[0-9]*$' || echo 0)
  if [ "$status" -eq 0 ]; then
    echo "$t: $execs executions in $secs s, no finding"
  else
    echo "$t: FINDING after $execs executions:"; grep -m3 -E 'ERROR|SUMMARY' "$corpus.log"
  fi
  rm -rf "$corpus" "$corpus.log"
done
