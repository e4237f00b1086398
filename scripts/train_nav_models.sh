#!/usr/bin/env bash
# Rebuilds the default navigation models in data/models/ from their seeds (deterministic:
# the same command gives the same files). About 2 minutes per model on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin/sonarvision}
for variant in fusion sonar-only vision-only; do
  "$BIN" nav train --variant "$variant" --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 \
    --epochs 100 --decay --mlp-seed 1 --jobs "${JOBS:-2}" --out "data/models/nav-$variant.json"
done
