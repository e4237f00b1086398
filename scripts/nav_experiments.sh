#!/usr/bin/env bash
# The fusion paper's claims as numbers (docs/experiments.md, "Navigation"): every controller
# on the same random worlds, the fusion controller under each sensor fault, DAgger against
# pure imitation, and processor A with and without landmark prediction. Deterministic.
# Over an hour on 2 cores with RUNS=200. Models trained here (no DAgger, no prediction)
# are kept in $OUT and reused: delete them after the teacher or the recipe changes.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/bin/sonarvision}
RUNS=${RUNS:-200}
FAULT_RUNS=${FAULT_RUNS:-100}
OUT=${OUT:-nav-experiments}
JOBS=${JOBS:-2}
mkdir -p "$OUT"
ev() { local name=$1; shift; "$BIN" nav eval --jobs "$JOBS" --pictures 2 --out "$OUT/$name" "$@" >/dev/null; echo "$OUT/$name"; }
for c in fusion sonar-only vision-only teacher; do
  ev "$c" --controller "$c" --runs "$RUNS" --seed 1
done
# Held-out worlds: the teacher's settings were searched on nav-obstacle:41..200 and
# nav-door:41..70 (part of the seed-1 set), so the fusion controller is also measured on
# worlds 1001.. that no choice saw.
ev fusion-heldout --controller fusion --runs "$RUNS" --seed 1001
ev teacher-heldout --controller teacher --runs "$RUNS" --seed 1001
ev fusion-no-safety --controller fusion --runs "$RUNS" --seed 1 --no-safety
ev fusion-no-predict --controller fusion --runs "$RUNS" --seed 1 --no-predict
# The safety layer's options: a memory of echoes driven past, and jambs placed from the landmark.
# The door guard (with its memory of the jambs), the corner margin, the arc check and the escape
# are on by default: the same worlds without each.
ev fusion-no-door-guard-1 --controller fusion --runs "$RUNS" --seed 1 --door-guard 0 --scenario door,obstacle
ev fusion-no-door-guard-1001 --controller fusion --runs "$RUNS" --seed 1001 --door-guard 0 --scenario door,obstacle
ev fusion-no-escape --controller fusion --runs "$RUNS" --seed 1 --escape-after 0 --scenario door,obstacle
ev fusion-no-door-memory --controller fusion --runs "$RUNS" --seed 1 --door-memory 0 --scenario door,obstacle
ev fusion-no-corner-margin --controller fusion --runs "$RUNS" --seed 1 --corner-margin 0 --scenario obstacle
ev fusion-no-arc-check --controller fusion --runs "$RUNS" --seed 1 --arc-reaction 0 --scenario obstacle
ev fusion-echo-memory-6s-3m --controller fusion --runs "$RUNS" --seed 1 --echo-memory 6 --echo-memory-range 3
ev fault-hide-both-echo-memory --controller fusion --runs "$FAULT_RUNS" --seed 1 --hide both --echo-memory 6 --echo-memory-range 3
ev fault-hide-both-edge-echoes --controller fusion --runs "$FAULT_RUNS" --seed 1 --hide both --edge-echoes
ev fault-hide-both-edge-echoes-memory --controller fusion --runs "$FAULT_RUNS" --seed 1 --hide both \
  --edge-echoes --echo-memory 6 --echo-memory-range 3
ev fault-dead-10deg --controller fusion --runs "$FAULT_RUNS" --seed 1 --dead-transducer 3
# Session 16: the echo joins off, with the default model (trained with them on).
ev fault-dead-10deg-no-join --controller fusion --runs "$FAULT_RUNS" --seed 1 --dead-transducer 3 \
  --join-echoes 0 --scenario door,obstacle
ev fusion-no-join --controller fusion --runs "$RUNS" --seed 1 --join-echoes 0 --scenario door,obstacle
ev fault-dropout-20 --controller fusion --runs "$FAULT_RUNS" --seed 1 --sonar-dropout 0.2
ev fault-false-echo --controller fusion --runs "$FAULT_RUNS" --seed 1 --false-echo-rate 0.02
ev fault-frame-loss-50 --controller fusion --runs "$FAULT_RUNS" --seed 1 --frame-loss 0.5
ev fault-frame-delay-300ms --controller fusion --runs "$FAULT_RUNS" --seed 1 --frame-delay 0.3
ev fault-hide-right --controller fusion --runs "$FAULT_RUNS" --seed 1 --hide right
ev fault-hide-both --controller fusion --runs "$FAULT_RUNS" --seed 1 --hide both
# Edge echoes (door jambs and box corners heard), which the models were not trained with.
for c in fusion teacher sonar-only; do
  ev "edge-echoes-$c" --controller "$c" --runs "$FAULT_RUNS" --seed 1 --edge-echoes
done
# The same without placing the jambs' echoes in the jambs' direction (on the beams' axes).
ev edge-echoes-fusion-no-jamb-echo --controller fusion --runs "$FAULT_RUNS" --seed 1 --edge-echoes \
  --jamb-echo-cone 0
# Session 10's options, off by default: the echo arc and echoes beside the body left clear.
ev fusion-echo-arc --controller fusion --runs "$FAULT_RUNS" --seed 1 --scenario door,obstacle --echo-arc 0.26
ev fusion-beside-clear --controller fusion --runs "$FAULT_RUNS" --seed 1 --scenario door,obstacle \
  --beside-clear 1
# A network trained with edge echoes, evaluated with them (fault-free and landmark hidden).
if [ ! -f "$OUT/nav-fusion-edges.json" ]; then
  "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 --epochs 100 \
    --decay --mlp-seed 1 --jobs "$JOBS" --edge-echoes --out "$OUT/nav-fusion-edges.json" 2>/dev/null
fi
ev edge-trained-fusion --controller fusion --model "$OUT/nav-fusion-edges.json" --runs "$FAULT_RUNS" \
  --seed 1 --edge-echoes
ev edge-trained-hide-both --controller fusion --model "$OUT/nav-fusion-edges.json" \
  --runs "$FAULT_RUNS" --seed 1 --edge-echoes --hide both
# Session 11's profile for a sonar that hears wall ends: jamb echoes found by their place too,
# the echo memory (the front beams' only while no door is known, 0.3 m), echoes beside the body
# clear. A network trained with the profile in the DAgger loop; every row and fault with it.
WALL_ENDS=(--edge-echoes --echo-memory 6 --echo-memory-range 0.3 --echo-memory-front without-door
  --jamb-echo-near 0.15 --beside-clear 1)
if [ ! -f "$OUT/nav-fusion-wall-ends.json" ]; then
  "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 --epochs 100 \
    --decay --mlp-seed 1 --jobs "$JOBS" "${WALL_ENDS[@]}" --out "$OUT/nav-fusion-wall-ends.json" 2>/dev/null
fi
WE=(--controller fusion --model "$OUT/nav-fusion-wall-ends.json" --seed 1 "${WALL_ENDS[@]}")
ev wall-ends-fusion "${WE[@]}" --runs "$RUNS"
ev wall-ends-teacher --controller teacher --seed 1 "${WALL_ENDS[@]}" --runs "$RUNS"
ev wall-ends-dropout-20 "${WE[@]}" --runs "$FAULT_RUNS" --sonar-dropout 0.2
ev wall-ends-dead-10deg "${WE[@]}" --runs "$FAULT_RUNS" --dead-transducer 3
ev wall-ends-false-echo "${WE[@]}" --runs "$FAULT_RUNS" --false-echo-rate 0.02
ev wall-ends-frame-loss-50 "${WE[@]}" --runs "$FAULT_RUNS" --frame-loss 0.5
ev wall-ends-frame-delay-300ms "${WE[@]}" --runs "$FAULT_RUNS" --frame-delay 0.3
ev wall-ends-hide-right "${WE[@]}" --runs "$FAULT_RUNS" --hide right
ev wall-ends-hide-both "${WE[@]}" --runs "$FAULT_RUNS" --hide both
# Session 12's profile: wall ends heard only within 1 m, the echo memory as in session 11, echoes
# beside the body clear; a network trained with it; every row and fault (door and pillar worlds).
CLOSE_ENDS=(--edge-echoes --edge-echo-range 1.0 --echo-memory 6 --echo-memory-range 0.3
  --echo-memory-front without-door --beside-clear 1)
if [ ! -f "$OUT/nav-fusion-close-ends.json" ]; then
  "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 --epochs 100 \
    --decay --mlp-seed 1 --jobs "$JOBS" "${CLOSE_ENDS[@]}" --out "$OUT/nav-fusion-close-ends.json" 2>/dev/null
fi
CE=(--controller fusion --model "$OUT/nav-fusion-close-ends.json" "${CLOSE_ENDS[@]}")
ev close-ends-fusion "${CE[@]}" --seed 1 --runs "$RUNS"
ev close-ends-heldout "${CE[@]}" --seed 1001 --runs "$FAULT_RUNS" --scenario door,obstacle
ev close-ends-teacher --controller teacher "${CLOSE_ENDS[@]}" --seed 1 --runs "$FAULT_RUNS" \
  --scenario door,obstacle
CF=("${CE[@]}" --seed 1 --runs "$FAULT_RUNS" --scenario door,obstacle)
ev close-ends-dropout-20 "${CF[@]}" --sonar-dropout 0.2
ev close-ends-dead-10deg "${CF[@]}" --dead-transducer 3
ev close-ends-false-echo "${CF[@]}" --false-echo-rate 0.02
ev close-ends-frame-loss-50 "${CF[@]}" --frame-loss 0.5
ev close-ends-frame-delay-300ms "${CF[@]}" --frame-delay 0.3
ev close-ends-hide-both "${CF[@]}" --hide both
# A fault mix in training (session 12, not kept): 30 % of the collection and DAgger runs meet one
# sensor fault; the fault rows with that network.
if [ ! -f "$OUT/nav-fusion-fault-mix.json" ]; then
  "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 --epochs 100 \
    --decay --mlp-seed 1 --jobs "$JOBS" --fault-mix 0.3 --out "$OUT/nav-fusion-fault-mix.json" 2>/dev/null
fi
FM=(--controller fusion --model "$OUT/nav-fusion-fault-mix.json" --seed 1 --runs "$FAULT_RUNS"
  --scenario door,obstacle)
ev fault-mix-fusion "${FM[@]}"
ev fault-mix-dead-10deg "${FM[@]}" --dead-transducer 3
ev fault-mix-false-echo "${FM[@]}" --false-echo-rate 0.02
ev fault-mix-hide-both "${FM[@]}" --hide both
# Pure imitation (no DAgger rounds) against the default (5 rounds), the same data seed.
if [ ! -f "$OUT/nav-fusion-nodagger.json" ]; then
  "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 0 --epochs 100 --decay --mlp-seed 1 \
    --jobs "$JOBS" --out "$OUT/nav-fusion-nodagger.json" 2>/dev/null
fi
ev fusion-nodagger --controller fusion --model "$OUT/nav-fusion-nodagger.json" --runs "$RUNS" --seed 1
# Processor A as in the paper (no prediction), for training and evaluation alike.
if [ ! -f "$OUT/nav-fusion-nopredict.json" ]; then
  "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 --epochs 100 \
    --decay --mlp-seed 1 --jobs "$JOBS" --no-predict --out "$OUT/nav-fusion-nopredict.json" 2>/dev/null
fi
ev fusion-trained-no-predict --controller fusion --model "$OUT/nav-fusion-nopredict.json" \
  --no-predict --runs "$RUNS" --seed 1
# Session 13: processor A's depth of a wall seen at an angle. The default recipe trained three
# times (--mlp-seed 1, 2, 3) with the new A and with the old one (--square-depth), each on the
# first 100 door and pillar worlds, fault-free and under four faults.
for a in wall square; do
  for s in 1 2 3; do
    AF=(); [ "$a" = square ] && AF=(--square-depth)
    m="$OUT/nav-fusion-$a-s$s.json"
    if [ ! -f "$m" ]; then
      "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 --epochs 100 \
        --decay --mlp-seed "$s" --jobs "$JOBS" "${AF[@]}" --out "$m" 2>/dev/null
    fi
    for row in "none:" "dropout:--sonar-dropout 0.2" "dead:--dead-transducer 3" \
               "false:--false-echo-rate 0.02" "delay:--frame-delay 0.3"; do
      k=${row%%:*}; f=${row#*:}
      # shellcheck disable=SC2086
      ev "depth-$a-s$s-$k" --controller fusion --model "$m" --runs "$FAULT_RUNS" --seed 1 \
        --scenario door,obstacle "${AF[@]}" $f
    done
  done
done
# Session 17: the floor memory (processor A's visual sonar; on by default, and the dead-end hold
# off), with the default model: the memory off, and the hold back on, fault-free and under faults.
for row in "none:" "dropout:--sonar-dropout 0.2" "dead:--dead-transducer 3" \
           "false:--false-echo-rate 0.02" "hide-right:--hide right" "hide-both:--hide both"; do
  k=${row%%:*}; f=${row#*:}
  # shellcheck disable=SC2086
  ev "no-floor-memory-$k" --controller fusion --runs "$FAULT_RUNS" --seed 1 --scenario door,obstacle \
    --floor-memory 0 $f
  # shellcheck disable=SC2086
  ev "dead-end-hold-$k" --controller fusion --runs "$FAULT_RUNS" --seed 1 --scenario door,obstacle \
    --dead-end-hold 1 $f
done
# Session 14: the dead-end hold (on by default until session 17). The default model with it off, under the
# landmark partly hidden and the faults whose contacts were doors met without a door known;
# and the hold needing no lone circle (it then also stops before a pillar met first).
for row in "hide-right:--hide right" "dropout:--sonar-dropout 0.2" "dead:--dead-transducer 3" \
           "false:--false-echo-rate 0.02"; do
  k=${row%%:*}; f=${row#*:}
  # shellcheck disable=SC2086
  ev "dead-end-off-$k" --controller fusion --runs "$FAULT_RUNS" --seed 1 --dead-end-hold 0 \
    --floor-memory 0 $f
done
ev dead-end-no-circle --controller fusion --runs "$FAULT_RUNS" --seed 1 --scenario door,obstacle \
  --dead-end-hold 1 --dead-end-circle 0 --floor-memory 0
ev dead-end-no-circle-hide-both --controller fusion --runs "$FAULT_RUNS" --seed 1 \
  --scenario door,obstacle --dead-end-hold 1 --dead-end-circle 0 --floor-memory 0 --hide both
# Session 15: a circle cut by the frame's edge is not a circle (the default). Session 14's
# model is the default recipe trained with --edge-circles; it is measured with the old detector
# and with the new one, on the first 100 door and pillar worlds, fault-free and under faults.
m="$OUT/nav-fusion-edge-circles.json"
if [ ! -f "$m" ]; then
  "$BIN" nav train --variant fusion --runs 40 --seed 1000 --dagger 5 --dagger-runs 20 --epochs 100 \
    --decay --mlp-seed 1 --jobs "$JOBS" --edge-circles --out "$m" 2>/dev/null
fi
for a in edge inside; do
  AF=(); [ "$a" = edge ] && AF=(--edge-circles)
  for row in "none:" "dropout:--sonar-dropout 0.2" "dead:--dead-transducer 3" \
             "false:--false-echo-rate 0.02" "loss:--frame-loss 0.5" "delay:--frame-delay 0.3"; do
    k=${row%%:*}; f=${row#*:}
    # shellcheck disable=SC2086
    ev "frame-edge-s14-model-$a-$k" --controller fusion --model "$m" --runs "$FAULT_RUNS" --seed 1 \
      --scenario door,obstacle "${AF[@]}" $f
  done
done
# The stall escape (off by default): the default model with --escape-stall 3, and with the
# side beams' echo memory as well, fault-free and under faults.
for row in "none:" "dropout:--sonar-dropout 0.2" "dead:--dead-transducer 3" \
           "false:--false-echo-rate 0.02" "loss:--frame-loss 0.5" "delay:--frame-delay 0.3" \
           "hide-both:--hide both" "hide-right:--hide right"; do
  k=${row%%:*}; f=${row#*:}
  # shellcheck disable=SC2086
  ev "escape-stall-3-$k" --controller fusion --runs "$FAULT_RUNS" --seed 1 --scenario door,obstacle \
    --escape-stall 3 $f
done
for row in "none:" "dead:--dead-transducer 3" "false:--false-echo-rate 0.02"; do
  k=${row%%:*}; f=${row#*:}
  # shellcheck disable=SC2086
  ev "escape-stall-3-side-memory-$k" --controller fusion --runs "$FAULT_RUNS" --seed 1 \
    --scenario door,obstacle --escape-stall 3 --echo-memory 6 --echo-memory-range 0.3 \
    --echo-memory-front never $f
done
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
