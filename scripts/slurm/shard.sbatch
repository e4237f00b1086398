#!/usr/bin/env bash
# One shard of a sonarvision batch command, as a task of a job array:
#   sbatch --array=0-$((N-1)) scripts/slurm/shard.sbatch OUT N COMMAND... [FLAGS...]
# Task I runs `sonarvision COMMAND... FLAGS... --shard I/N --out OUT/shard-I`; a task that is
# requeued or submitted again resumes where it stopped. SV_BIN names the binary (default:
# sonarvision on PATH).
#SBATCH --job-name=sv-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
out=$1 n=$2
shift 2
i=${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=0-N-1}
mkdir -p "$out"
exec "${SV_BIN:-sonarvision}" "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$i/$n" \
  --out "$out/shard-$i"
