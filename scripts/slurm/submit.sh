#!/usr/bin/env bash
# Submits a sonarvision batch command as N shards (a job array) and the merge that waits for
# them (--dependency=afterok); prints the merge job's id. The merged output is OUT/merged.
#   scripts/slurm/submit.sh N OUT COMMAND... [FLAGS...]
#   e.g. scripts/slurm/submit.sh 64 /scratch/eval nav eval --runs 2000 --seed 1
# SBATCH_* variables (SBATCH_PARTITION, SBATCH_ACCOUNT, ...) reach both sbatch calls.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 N OUT COMMAND... [FLAGS...]" >&2
  exit 2
fi
n=$1 out=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
array=$(sbatch --parsable --array=0-$((n - 1)) --chdir="$out" "$here/shard.sbatch" "$out" "$n" "$@")
array=${array%%;*}
sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes --chdir="$out" \
  "$here/merge.sbatch" "$out" "$n" "$@"
