#!/usr/bin/env bash
# The object detector the Rc scenario uses (data/cascades/shapes.xml), from its seed: 340
# rendered views per class (mirrored: 1360 positives) and 1200 object-free arena frames as
# negatives, then 20 stages of 32 x 24 Haar stumps. The negatives are cut on a grid finer than
# traincascade's (quarter-window steps, 1.19 scale steps) because the arena's plain walls and
# floor leave few windows the detector does not skip as flat. A few minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin/sonarvision}
WORK=${WORK:-$(mktemp -d)}
"$BIN" cascade samples --out "$WORK/samples" --per-class 340 --negatives 1200 --seed 1
"$BIN" cascade train --pos "$WORK/samples/pos" --neg "$WORK/samples/neg" --width 32 --height 24 \
  --stages 20 --neg-step 0.25 --neg-scale-step 1.19 --seed 1 --out "$WORK/shapes.xml"
mkdir -p data/cascades
cp "$WORK/shapes.xml" data/cascades/shapes.xml
echo "data/cascades/shapes.xml"
