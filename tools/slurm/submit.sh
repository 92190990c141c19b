#!/usr/bin/env bash
# Submits `rsym batch` over a manifest as a Slurm job array of N shards, and a merge job that
# starts when every task has ended (--dependency=afterany) and runs `rsym merge`.
#
#   tools/slurm/submit.sh [options] MANIFEST RESULTS [-- rsym batch options]
#     --tasks N          array size = number of shards (default 4; at most the manifest's shapes)
#     --cpus-per-task C  cores per task, passed on as rsym batch --threads C (default 2)
#     --max-running M    run at most M tasks at once (sbatch --array=...%M)
#     --rsym PATH        the rsym binary the jobs run (default: rsym on PATH, else build/rsym)
#     --logs DIR         where Slurm writes each job's output (default RESULTS/slurm-logs)
# Other sbatch settings come from sbatch's own environment variables, e.g. SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_TIMELIMIT. MANIFEST, RESULTS, the data and rsym must be on a file
# system that every node sees. Prints `array_job=ID` and `merge_job=ID`.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
tasks=4 cpus=2 max_running="" rsym="" logs=""
while [ $# -gt 0 ]; do
  case $1 in
    --tasks) tasks=$2; shift 2 ;;
    --cpus-per-task) cpus=$2; shift 2 ;;
    --max-running) max_running=$2; shift 2 ;;
    --rsym) rsym=$2; shift 2 ;;
    --logs) logs=$2; shift 2 ;;
    -h | --help) usage ;;
    --) break ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -ge 2 ] || usage
manifest=$1 results=$2
shift 2
[ "${1:-}" != "--" ] || shift

for n in "$tasks" "$cpus" ${max_running:+"$max_running"}; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: expected a positive integer, got '$n'" >&2; exit 2; }
done
[ -f "$manifest" ] || { echo "submit.sh: error: $manifest: no such manifest" >&2; exit 3; }
if [ -z "$rsym" ]; then
  rsym=$(command -v rsym || echo "$here/../../build/rsym")
fi
[ -x "$rsym" ] || { echo "submit.sh: error: $rsym: not an executable rsym (use --rsym PATH)" >&2; exit 3; }

# No more shards than shapes: a shard without shapes would be a task with nothing to do.
shapes=$(grep -cvE '^[[:space:]]*(#|$)' "$manifest" || true)
[ "$shapes" -gt 0 ] || { echo "submit.sh: error: $manifest: no shapes" >&2; exit 3; }
[ "$tasks" -le "$shapes" ] || tasks=$shapes

mkdir -p "$results"
manifest=$(cd "$(dirname "$manifest")" && pwd)/$(basename "$manifest")
results=$(cd "$results" && pwd)
rsym=$(cd "$(dirname "$rsym")" && pwd)/$(basename "$rsym")
logs=${logs:-$results/slurm-logs}
mkdir -p "$logs"

array=$(sbatch --parsable --export=ALL,RSYM="$rsym" \
  --array="0-$((tasks - 1))${max_running:+%$max_running}" --cpus-per-task="$cpus" \
  --output="$logs/rsym-batch-%A_%a.out" \
  "$here/rsym-batch.sbatch" "$manifest" "$results" "$@")
array=${array%%;*}  # --parsable prints ID or ID;CLUSTER
merge=$(sbatch --parsable --export=ALL,RSYM="$rsym" --dependency="afterany:$array" \
  --output="$logs/rsym-merge-%j.out" \
  "$here/rsym-merge.sbatch" "$results" "$tasks")
merge=${merge%%;*}
echo "array_job=$array"
echo "merge_job=$merge"
echo "submit.sh: $tasks shards of $manifest -> $results; logs in $logs" >&2
