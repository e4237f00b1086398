#!/usr/bin/env bash
# Joins the N shards that shard.sbatch wrote into OUT/merged, the output of the unsharded run:
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/merge.sbatch OUT N COMMAND... [FLAGS...]
# with the same COMMAND and FLAGS as the array (`experiment` is joined by `experiment merge`).
# SV_MERGED names the output instead of OUT/merged (e.g. an .arff file for `nav collect`).
#SBATCH --job-name=sv-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail
out=$1 n=$2
shift 2
dirs=()
for ((i = 0; i < n; i++)); do dirs+=("$out/shard-$i"); done
if [ "$1" = experiment ]; then
  exec "${SV_BIN:-sonarvision}" experiment merge "${dirs[@]}" --out "${SV_MERGED:-$out/merged}"
fi
exec "${SV_BIN:-sonarvision}" "$@" --merge "${dirs[@]}" --out "${SV_MERGED:-$out/merged}"
