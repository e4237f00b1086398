#!/usr/bin/env bash
# The fusion paper's claims as numbers (docs/results.md, "Navigation"): every controller on
# the same random worlds, the paper's controller (data/profiles/paper.yaml), each part of the
# safety layer taken away, the fusion controller under each sensor fault, DAgger against pure
# imitation, and processor A trained and run without landmark prediction. Deterministic.
# About an hour on 2 cores with RUNS=200. Models trained here are kept in $OUT and reused:
# delete them after the teacher or the recipe changes.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin/sonarvision}
RUNS=${RUNS:-200}
FAULT_RUNS=${FAULT_RUNS:-100}
OUT=${OUT:-nav-experiments}
JOBS=${JOBS:-2}
mkdir -p "$OUT"
ev() { local name=$1; shift; "$BIN" nav eval --jobs "$JOBS" --out "$OUT/$name" "$@" >/dev/null; echo "$OUT/$name"; }
train() {  # out-file, extra nav train options
  local out=$1; shift
  if [ ! -f "$out" ]; then
    "$BIN" nav train --variant fusion --runs 40 --seed 1000 --epochs 100 --decay --mlp-seed 1 \
      --jobs "$JOBS" "$@" --out "$out" 2>/dev/null
  fi
}
for c in fusion sonar-only vision-only teacher; do
  ev "$c" --controller "$c" --runs "$RUNS" --seed 1
done
# Held-out worlds: the teacher's settings were searched on nav-obstacle:41..200 and
# nav-door:41..70 (part of the seed-1 set), so the fusion controller is also measured on
# worlds 1001.. that no choice saw.
ev fusion-heldout --controller fusion --runs "$RUNS" --seed 1001
ev teacher-heldout --controller teacher --runs "$RUNS" --seed 1001
# The paper's controller (no prediction, no safety layer), and each of its two changes alone.
ev fusion-paper --controller fusion --runs "$RUNS" --seed 1 --profile paper
ev fusion-no-safety --controller fusion --runs "$RUNS" --seed 1 --set safety.enabled=false
ev fusion-no-predict --controller fusion --runs "$RUNS" --seed 1 --set vision.predict=false
# Each part of the safety layer taken away, the same worlds.
ev fusion-no-door-guard-1 --controller fusion --runs "$RUNS" --seed 1 --set safety.door_guard_m=0 \
  --scenario door,obstacle
ev fusion-no-door-guard-1001 --controller fusion --runs "$RUNS" --seed 1001 \
  --set safety.door_guard_m=0 --scenario door,obstacle
ev fusion-no-escape --controller fusion --runs "$RUNS" --seed 1 --set safety.escape_after_s=0 \
  --scenario door,obstacle
ev fusion-no-door-memory --controller fusion --runs "$RUNS" --seed 1 --set safety.door_memory_s=0 \
  --scenario door,obstacle
ev fusion-no-corner-margin --controller fusion --runs "$RUNS" --seed 1 \
  --set speed.corner_margin_m=0 --scenario obstacle
ev fusion-no-arc-check --controller fusion --runs "$RUNS" --seed 1 --set safety.arc_reaction_s=0 \
  --scenario obstacle
ev fusion-no-join --controller fusion --runs "$RUNS" --seed 1 --set safety.join_echoes_m=0 \
  --scenario door,obstacle
# The sensor faults (the paper's Fig. 7: the landmark's circles hidden).
FAULTS=("none:" "dropout-20:--sonar-dropout 0.2" "dead-10deg:--dead-transducer 3"
  "false-echo:--false-echo-rate 0.02" "frame-loss-50:--frame-loss 0.5"
  "frame-delay-300ms:--frame-delay 0.3" "hide-right:--hide right" "hide-both:--hide both")
for row in "${FAULTS[@]}"; do
  k=${row%%:*}; f=${row#*:}
  # shellcheck disable=SC2086
  ev "fault-$k" --controller fusion --runs "$FAULT_RUNS" --seed 1 $f
  # The same without the floor memory (processor A's visual sonar kept by odometry).
  # shellcheck disable=SC2086
  ev "no-floor-memory-$k" --controller fusion --runs "$FAULT_RUNS" --seed 1 --scenario door,obstacle \
    --set safety.floor_memory_m=0 $f
done
ev fault-dead-10deg-no-join --controller fusion --runs "$FAULT_RUNS" --seed 1 --dead-transducer 3 \
  --set safety.join_echoes_m=0 --scenario door,obstacle
# Edge echoes (door jambs and box corners heard), which the models were not trained with, and
# the same without placing the jambs' echoes in the jambs' direction (on the beams' axes).
for c in fusion teacher sonar-only; do
  ev "edge-echoes-$c" --controller "$c" --runs "$FAULT_RUNS" --seed 1 --edge-echoes
done
ev edge-echoes-fusion-no-jamb-echo --controller fusion --runs "$FAULT_RUNS" --seed 1 --edge-echoes \
  --set safety.jamb_echo_cone_rad=0
ev fault-hide-both-edge-echoes --controller fusion --runs "$FAULT_RUNS" --seed 1 --hide both --edge-echoes
# Pure imitation (no DAgger rounds) against the default (5 rounds), the same data seed.
train "$OUT/nav-fusion-nodagger.json" --dagger 0
ev fusion-nodagger --controller fusion --model "$OUT/nav-fusion-nodagger.json" --runs "$RUNS" --seed 1
# Processor A as in the paper (no prediction), for training and evaluation alike.
train "$OUT/nav-fusion-nopredict.json" --dagger 5 --dagger-runs 20 --set vision.predict=false
ev fusion-trained-no-predict --controller fusion --model "$OUT/nav-fusion-nopredict.json" \
  --set vision.predict=false --runs "$RUNS" --seed 1
# One table of everything.
python3 - "$OUT" <<'PY'
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
rows = []
for d in sorted(p for p in out.iterdir() if (p / "summary.md").exists()):
    lines = (d / "summary.md").read_text().splitlines()
    rows.append((d.name, lines[2:]))
head = (out / rows[0][0] / "summary.md").read_text().splitlines()[:2]
with open(out / "all.md", "w") as f:
    f.write("| run " + head[0] + "\n|---" + head[1] + "\n")
    for name, lines in rows:
        for l in lines:
            f.write("| " + name + " " + l + "\n")
print(out / "all.md")
PY
