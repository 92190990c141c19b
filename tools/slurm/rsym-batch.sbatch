#!/usr/bin/env bash
# One task of the rsym job array: shard K of N of the manifest, where K is this task's index
# in the array and N the array's size. Every task writes its own shapes' results files and
# RESULTS/summary.shard-K-of-N.ndjson; the dependent merge job (rsym-merge.sbatch) then writes
# RESULTS/summary.ndjson and RESULTS/index.h5. Submit both with tools/slurm/submit.sh.
#
#   sbatch --array=0-(N-1) rsym-batch.sbatch MANIFEST RESULTS [more rsym batch options]
#
# Environment: RSYM, the rsym binary (default: rsym on PATH); submit.sh passes its absolute path.
# Every task runs with --resume: a task that is resubmitted after a failure or a time limit
# skips the shapes whose results files are already complete.
#SBATCH --job-name=rsym-batch
#SBATCH --cpus-per-task=2
#SBATCH --open-mode=append
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "rsym-batch.sbatch: usage: sbatch --array=0-(N-1) rsym-batch.sbatch MANIFEST RESULTS [rsym batch options]" >&2
  exit 2
fi
manifest=$1
results=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?rsym-batch.sbatch must run as a job array task (sbatch --array=0-N)}"

# The shard index counts from the array's first index, so --array=1-8 shards like 0-7. A
# stepped or listed array (0-9:2, 1,3,7) would leave shards that no task runs: refuse it.
first=${SLURM_ARRAY_TASK_MIN:-0}
last=${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_ID}
count=${SLURM_ARRAY_TASK_COUNT:-$((last - first + 1))}
if [ $((last - first + 1)) -ne "$count" ]; then
  echo "rsym-batch.sbatch: the array must be a contiguous range (got ${count} tasks between ${first} and ${last})" >&2
  exit 2
fi
shard=$((SLURM_ARRAY_TASK_ID - first))/$count

echo "rsym-batch.sbatch: job ${SLURM_ARRAY_JOB_ID:-?} task ${SLURM_ARRAY_TASK_ID} on $(hostname): shard ${shard}"
exec "${RSYM:-rsym}" batch "$manifest" -o "$results" --shard "$shard" --resume \
  --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
