#!/usr/bin/env bash
# The recognition paper's data and grid as a Slurm job chain:
#   1. two job arrays of N `shapes dataset` shards: Ru's ultrasonic samples and the image
#      samples (IMAGE_SCENARIO), the shards sharing out the first RUNS_RU / RUNS_IMAGE arenas;
#   2. their merges into OUT/ultrasonic.arff and OUT/image.arff (afterok), each byte for byte
#      the one-machine `shapes dataset` with the same flags;
#   3. a job array of GRID_SHARDS `experiment` shards on the two data sets, after both merges,
#      and its `experiment merge` into OUT/grid/merged (tables.md, cells.csv, ROC pictures).
#   scripts/slurm/recognition.sh N OUT
# Environment: SEED (1000), SAMPLES_RU (60), SAMPLES_IMAGE (222), RUNS_RU (240), RUNS_IMAGE
# (1200), IMAGE_SCENARIO (ruc), DATASET (flags for both `shapes dataset`, e.g. "--camera
# clean"), GRID_SHARDS (40: one unit of the paper's grid each), EXPERIMENT (flags for
# `experiment`, e.g. "--mode fast"); SV_BIN, SBATCH_* as for submit.sh. If a data set's runs
# are too few, its merge fails naming the --runs it needs: submit this again with a larger
# RUNS_*, and the shards keep the runs they have. Prints the id of the grid's merge job.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 N OUT" >&2
  exit 2
fi
n=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
seed=${SEED:-1000}
read -r -a dataset <<<"${DATASET:-}"
read -r -a experiment <<<"${EXPERIMENT:-}"
merges=()
# Submits the shards of one data set and their merge into OUT/NAME.arff.
submit_dataset() {
  local name=$1 scenario=$2 samples=$3 runs=$4
  local cmd=(shapes dataset --scenario "$scenario" --samples "$samples" --seed "$seed"
    --runs "$runs" "${dataset[@]}")
  local array
  array=$(sbatch --parsable --array=0-$((n - 1)) --chdir="$out" \
    "$here/shard.sbatch" "$out/$name" "$n" "${cmd[@]}")
  array=${array%%;*}
  merges+=("$(sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
    --chdir="$out" --export=ALL,SV_MERGED="$out/$name.arff" \
    "$here/merge.sbatch" "$out/$name" "$n" "${cmd[@]}")")
}
submit_dataset ultrasonic ru "${SAMPLES_RU:-60}" "${RUNS_RU:-240}"
submit_dataset image "${IMAGE_SCENARIO:-ruc}" "${SAMPLES_IMAGE:-222}" "${RUNS_IMAGE:-1200}"
after=$(IFS=: && echo "${merges[*]}")
grid=(experiment "$out/image.arff" "$out/ultrasonic.arff" "${experiment[@]}")
shards=${GRID_SHARDS:-40}
array=$(sbatch --parsable --dependency=afterok:"$after" --kill-on-invalid-dep=yes \
  --array=0-$((shards - 1)) --chdir="$out" "$here/shard.sbatch" "$out/grid" "$shards" "${grid[@]}")
array=${array%%;*}
sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes --chdir="$out" \
  "$here/merge.sbatch" "$out/grid" "$shards" "${grid[@]}"
