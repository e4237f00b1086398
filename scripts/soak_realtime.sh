#!/usr/bin/env bash
# Repeats the real-time end-to-end tests (robot run against sim serve over TCP and over a
# pseudo-terminal, each a 12 s wall-clock closed loop) N times (default 50) and prints the pass
# count; the log of each failed round is kept in build/soak_realtime/.
# Usage: bash scripts/soak_realtime.sh [N] (after building e2e_robot_test in build/)
set -uo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-50}
bin=build/tests/e2e/e2e_robot_test
[ -x "$bin" ] || { echo "soak_realtime: build $bin first (ninja -C build e2e_robot_test)"; exit 2; }
logs=build/soak_realtime
rm -rf "$logs" && mkdir -p "$logs"
passed=0
start=$(date +%s)
for i in $(seq 1 "$rounds"); do
  if "$bin" --gtest_filter='RobotRun.CorridorThrough*' > "$logs/round-$i.log" 2>&1; then
    passed=$((passed + 1))
    rm -f "$logs/round-$i.log"
  else
    echo "round $i: FAILED ($logs/round-$i.log)"
    grep -m5 -E 'Failure|Expected|Which is|actual' "$logs/round-$i.log" || true
  fi
  echo "round $i: $passed of $i passed ($(($(date +%s) - start)) s)"
done
echo "soak_realtime: $passed of $rounds passed"
[ "$passed" -eq "$rounds" ]
