#!/usr/bin/env bash
# `nav train --dagger K` as a Slurm job chain; the last model, OUT/model-K.json, has the bytes
# of the one-machine `nav train --dagger K` with the same flags. Round r (0..K):
#   1. a job array of N `nav collect` shards (round 0: the teacher, RUNS runs per scenario from
#      SEED with noise PERTURB; round r >= 1: model r-1 drives DAGGER_RUNS runs per scenario
#      from SEED + 100000 r, no noise, the teacher labels), after round r-1's training;
#   2. their merge into OUT/data-r.arff (afterok);
#   3. `nav train --dagger r --round-data OUT/data-0.arff ... OUT/data-r.arff` into
#      OUT/model-r.json (afterok).
#   scripts/slurm/dagger.sh N OUT K
# Environment: RUNS (30), DAGGER_RUNS (15), SEED (1000), PERTURB (0.25), the defaults of
# `nav train`; COMMON: flags for both commands (e.g. "--profile paper --edge-echoes"); TRAIN:
# flags for `nav train` only (e.g. "--epochs 200"); SV_BIN, SBATCH_* as for submit.sh.
# Prints the id of the last training job.
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 N OUT K" >&2
  exit 2
fi
n=$1 out=$2 k=$3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
runs=${RUNS:-30} dagger_runs=${DAGGER_RUNS:-15} seed=${SEED:-1000} perturb=${PERTURB:-0.25}
read -r -a common <<<"${COMMON:-}"
read -r -a train <<<"${TRAIN:-}"
bin=${SV_BIN:-sonarvision}
train_flags=(--runs "$runs" --seed "$seed" --perturb "$perturb" --dagger-runs "$dagger_runs"
  "${common[@]}" "${train[@]}")
after=() data=()
for ((r = 0; r <= k; r++)); do
  if [ "$r" -eq 0 ]; then
    collect=(nav collect --runs "$runs" --seed "$seed" --perturb "$perturb" "${common[@]}")
  else
    collect=(nav collect --runs "$dagger_runs" --seed $((seed + 100000 * r)) --perturb 0
      --driver "$out/model-$((r - 1)).json" "${common[@]}")
  fi
  array=$(sbatch --parsable "${after[@]}" --array=0-$((n - 1)) --chdir="$out" \
    "$here/shard.sbatch" "$out/collect-$r" "$n" "${collect[@]}")
  array=${array%%;*}
  merge=$(sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
    --chdir="$out" --export=ALL,SV_MERGED="$out/data-$r.arff" \
    "$here/merge.sbatch" "$out/collect-$r" "$n" "${collect[@]}")
  data+=("$out/data-$r.arff")
  cmd=$(printf '%q ' "$bin" nav train "${train_flags[@]}" --dagger "$r" --round-data "${data[@]}" \
    --out "$out/model-$r.json")
  job=$(sbatch --parsable --dependency=afterok:"$merge" --kill-on-invalid-dep=yes \
    --chdir="$out" --job-name=sv-train-$r --wrap "$cmd")
  after=(--dependency=afterok:"$job" --kill-on-invalid-dep=yes)
done
echo "$job"
