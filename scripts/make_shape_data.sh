#!/usr/bin/env bash
# The recognition paper's datasets and the default classifiers, from their seeds (about 16
# minutes on 2 cores, nearly all of it the Ruc runs through the webcam: 1,850 CPU-s): 60
# ultrasonic samples from Ru runs in arenas shapes:1000.., 222 image samples (111 per class)
# from Ruc runs in arenas shapes:2000.., and the 8-5-2 and 13-7-2
# networks trained on them with the paper's parameters (lr 0.9, momentum 0.2, 25 epochs).
# Scenario evaluations use arenas from shapes:1, well clear of both.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin/sonarvision}
JOBS=${JOBS:-2}
mkdir -p data/shapes data/models
"$BIN" shapes dataset --scenario ru --samples 60 --seed 1000 --jobs "$JOBS" --out data/shapes/ultrasonic.arff
"$BIN" shapes dataset --scenario ruc --samples 222 --seed 2000 --jobs "$JOBS" --out data/shapes/image.arff
"$BIN" mlp train data/shapes/ultrasonic.arff --lr 0.9 --momentum 0.2 --epochs 25 \
  --model data/models/shapes-ultrasonic.json
"$BIN" mlp train data/shapes/image.arff --lr 0.9 --momentum 0.2 --epochs 25 \
  --model data/models/shapes-image.json
