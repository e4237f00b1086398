#!/usr/bin/env bash
# Makes a seed corpus for a fuzzer in a fresh temporary folder and prints its path.
#   arff: Weka's example data sets (Debian's weka package, /usr/share/doc/weka/examples) under
#         40 KB, and the fixtures in data/weka/ (the larger examples only slow the mutator).
# Usage: bash scripts/fuzz_seeds.sh arff
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(mktemp -d)
case "${1:-}" in
  arff)
    find /usr/share/doc/weka/examples data/weka -name '*.arff' -size -40k -exec cp {} "$dir" \; 2>/dev/null || true
    ;;
  *)
    echo "fuzz_seeds: unknown corpus '${1:-}' (arff)" >&2
    rm -rf "$dir"
    exit 2
    ;;
esac
echo "$dir"
