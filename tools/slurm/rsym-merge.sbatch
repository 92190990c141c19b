#!/usr/bin/env bash
# The job that runs after every task of the rsym array (tools/slurm/submit.sh submits it with
# --dependency=afterany): `rsym merge RESULTS` builds RESULTS/summary.ndjson and RESULTS/index.h5
# across the shards.
#
#   sbatch --dependency=afterany:ARRAY_JOB rsym-merge.sbatch RESULTS N
#
# N is the array's size. A shard whose task died before writing its summary
# (RESULTS/summary.shard-K-of-N.ndjson) is named, and the job fails after merging the rest, so
# that the user resubmits (submit.sh again: --resume skips the finished shapes).
# Environment: RSYM, the rsym binary (default: rsym on PATH).
#SBATCH --job-name=rsym-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "rsym-merge.sbatch: usage: sbatch rsym-merge.sbatch RESULTS N" >&2
  exit 2
fi
results=$1
shards=$2

missing=()
for ((k = 0; k < shards; k++)); do
  [ -f "$results/summary.shard-$k-of-$shards.ndjson" ] || missing+=("$k")
done
"${RSYM:-rsym}" merge "$results"
if [ ${#missing[@]} -gt 0 ]; then
  echo "rsym-merge.sbatch: shards ${missing[*]} of $shards wrote no summary; resubmit to finish them" >&2
  exit 1
fi
