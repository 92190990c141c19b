#!/usr/bin/env bash
# The logic of the Slurm scripts without a cluster: tools/slurm/rsym-batch.sbatch run with the
# environment Slurm gives an array task, rsym-merge.sbatch, and submit.sh with a recording
# `sbatch` first on PATH. rsym is replaced by a script that records its arguments, so what is
# checked is exactly the command line each script builds. (test_slurm_array.sh runs the same
# scripts through a real Slurm and a real rsym.)
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
slurm=$repo/tools/slurm
work=$(mktemp -d /tmp/rsym-slurm-scripts.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
checks=0
check() {  # check DESCRIPTION EXPECTED ACTUAL
  checks=$((checks + 1))
  if [ "$2" = "$3" ]; then
    echo "ok: $1"
  else
    echo "FAIL: $1"; echo "  expected: $2"; echo "  actual:   $3"
    failures=$((failures + 1))
  fi
}

# A stand-in rsym that records its arguments, one invocation per line.
cat > "$work/rsym" <<EOF
#!/usr/bin/env bash
echo "\$*" >> "$work/rsym.calls"
EOF
chmod +x "$work/rsym"
export RSYM=$work/rsym

# Runs rsym-batch.sbatch as array task ID of an array MIN..MAX with COUNT tasks.
run_task() {
  : > "$work/rsym.calls"
  SLURM_ARRAY_JOB_ID=7 SLURM_ARRAY_TASK_ID=$1 SLURM_ARRAY_TASK_MIN=$2 SLURM_ARRAY_TASK_MAX=$3 \
    SLURM_ARRAY_TASK_COUNT=$4 SLURM_CPUS_PER_TASK=3 \
    bash "$slurm/rsym-batch.sbatch" m.txt out --data-root /d >/dev/null 2>"$work/stderr"
}

run_task 0 0 3 4
check "task 0 of --array=0-3" "batch m.txt -o out --shard 0/4 --resume --threads 3 --data-root /d" "$(cat "$work/rsym.calls")"
run_task 3 0 3 4
check "task 3 of --array=0-3" "batch m.txt -o out --shard 3/4 --resume --threads 3 --data-root /d" "$(cat "$work/rsym.calls")"
run_task 8 1 8 8
check "task 8 of --array=1-8 is shard 7/8" "batch m.txt -o out --shard 7/8 --resume --threads 3 --data-root /d" "$(cat "$work/rsym.calls")"
set +e
run_task 4 0 8 5
status=$?
set -e
check "a stepped array (0-8:2) is refused with exit 2" "2 " "$status $(cat "$work/rsym.calls")"
set +e
env -u SLURM_ARRAY_TASK_ID bash "$slurm/rsym-batch.sbatch" m.txt out 2>/dev/null
status=$?
set -e
check "outside an array the task script refuses to run" "yes" "$([ $status -ne 0 ] && echo yes)"

# The merge job: runs rsym merge, and fails naming the shards without a summary.
mkdir -p "$work/results"
touch "$work/results/summary.shard-0-of-3.ndjson" "$work/results/summary.shard-2-of-3.ndjson"
: > "$work/rsym.calls"
set +e
bash "$slurm/rsym-merge.sbatch" "$work/results" 3 2>"$work/stderr"
status=$?
set -e
check "merge runs rsym merge even with a shard missing" "merge $work/results" "$(cat "$work/rsym.calls")"
check "merge fails when shard 1 of 3 wrote no summary" "1 yes" "$status $(grep -q 'shards 1 of 3' "$work/stderr" && echo yes)"
touch "$work/results/summary.shard-1-of-3.ndjson"
check "merge succeeds with every shard summary" "0" "$(bash "$slurm/rsym-merge.sbatch" "$work/results" 3 >/dev/null; echo $?)"

# submit.sh against a recording sbatch: job ids 41 (the array) and 42 (the merge).
mkdir -p "$work/bin"
cat > "$work/bin/sbatch" <<EOF
#!/usr/bin/env bash
echo "\$*" >> "$work/sbatch.calls"
n=\$(wc -l < "$work/sbatch.calls")
echo "\$((40 + n))"
EOF
chmod +x "$work/bin/sbatch"
printf '# comment\n\nset a builtin:cube - -\nset b builtin:torus - -\nset c builtin:sphere - -\n' > "$work/m.txt"
: > "$work/sbatch.calls"
out=$(PATH=$work/bin:$PATH bash "$slurm/submit.sh" --tasks 8 --cpus-per-task 2 --max-running 2 \
  --rsym "$work/rsym" "$work/m.txt" "$work/res" -- --only 'set/*' 2>/dev/null)
check "submit.sh prints both job ids" "array_job=41 merge_job=42" "$(echo $out)"
first=$(sed -n 1p "$work/sbatch.calls")
second=$(sed -n 2p "$work/sbatch.calls")
check "the array has one task per shape at most (8 asked, 3 shapes), 2 at once" "yes" \
  "$(grep -q -- '--array=0-2%2 ' <<<"$first" && echo yes)"
check "array tasks get the manifest, results and the extra batch options" "yes" \
  "$(grep -q -- "rsym-batch.sbatch $work/m.txt $work/res --only set/\*$" <<<"$first" && echo yes)"
check "array tasks get cores and the rsym path" "yes" \
  "$(grep -q -- "--export=ALL,RSYM=$work/rsym .*--cpus-per-task=2" <<<"$first" && echo yes)"
check "the merge depends on the whole array and knows its size" "yes" \
  "$(grep -q -- "--dependency=afterany:41 .*rsym-merge.sbatch $work/res 3$" <<<"$second" && echo yes)"
check "Slurm log directory created" "yes" "$([ -d "$work/res/slurm-logs" ] && echo yes)"
set +e
PATH=$work/bin:$PATH bash "$slurm/submit.sh" --rsym "$work/rsym" "$work/missing.txt" "$work/res" 2>/dev/null
status=$?
set -e
check "a missing manifest is exit 3" "3" "$status"

echo "test_slurm_scripts: $((checks - failures)) passed, $failures failed"
[ $failures -eq 0 ]
