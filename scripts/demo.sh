#!/usr/bin/env bash
# The main job on built-in defaults: set up, build, run `sonarvision demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/bin/sonarvision demo --out demo-out "$@"
