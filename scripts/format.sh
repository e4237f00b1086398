#!/usr/bin/env bash
# Rewrites every C++ file in place with the project's .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
find src apps bench fuzz tests -name '*.h' -o -name '*.cc' | xargs clang-format -i
