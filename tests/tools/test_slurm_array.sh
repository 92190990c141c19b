#!/usr/bin/env bash
# End to end through a real Slurm: starts a private single-node cluster on localhost
# (tools/slurm/local-cluster.sh), submits a 2-task rsym batch array over a 3-shape manifest of
# generated tori with tools/slurm/submit.sh, waits for the dependent merge job, and checks:
#   - every array task and the merge job COMPLETED with exit code 0;
#   - each task ran its own shard (0/2 and 1/2) and wrote its own summary shard;
#   - every shape has its results file, and is in exactly one shard summary;
#   - RESULTS/summary.ndjson has every shape exactly once;
#   - every /<set>/<shape> link of RESULTS/index.h5 resolves to that shape's results file.
# Then it stops the daemons and deletes everything, also on failure or timeout.
#
#   tests/tools/test_slurm_array.sh RSYM_BINARY
# Exit codes: 0 pass, 1 fail, 77 skipped (CTest shows "Skipped") when Slurm cannot run here:
# not root, or Debian's slurmctld/slurmd/slurm-client/munge are not installed. Under CI=true a
# skip is a failure, because .ci/install-deps installs them.
set -euo pipefail
rsym=$(realpath "${1:?usage: $0 RSYM_BINARY}")
repo=$(cd "$(dirname "$0")/../.." && pwd)
python=/usr/bin/python3

skip() {
  if [ "${CI:-}" = true ]; then
    echo "test_slurm_array: FAIL: $1 (under CI the Slurm test must run; see .ci/install-deps)"
    exit 1
  fi
  echo "test_slurm_array: SKIPPED: $1"
  exit 77
}
fail() { echo "test_slurm_array: FAIL: $*"; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "needs root to start slurmd"
for program in slurmctld slurmd sbatch squeue scontrol munged mungekey; do
  command -v "$program" >/dev/null || skip "$program not installed (apt-get install slurmctld slurmd slurm-client munge)"
done
# The help texts are captured first: with pipefail, `rsym --help | grep -q` fails whenever grep
# exits before rsym has written everything (SIGPIPE), which would make this check flaky.
help_text=$("$rsym" --help)
batch_help=$("$rsym" batch --help)
for subcommand in batch merge; do
  grep -qE "^ +$subcommand " <<<"$help_text" || fail "$rsym has no $subcommand subcommand"
done
grep -q -- --shard <<<"$batch_help" || fail "$rsym batch has no --shard option"

work=$(mktemp -d /tmp/rsym-slurm-test.XXXXXX)
cluster=$work/cluster
cleanup() {
  local status=$?
  if [ $status -ne 0 ] && [ -d "$cluster" ]; then
    echo "--- logs (test failed) ---"
    tail -n 20 "$cluster"/slurmctld.log "$cluster"/slurmd.log 2>/dev/null || true
    tail -n 40 "$work"/results/slurm-logs/* 2>/dev/null || true
  fi
  "$repo/tools/slurm/local-cluster.sh" stop "$cluster" || true
  rm -rf "$work"
  exit $status
}
trap cleanup EXIT
trap 'exit 1' INT TERM

if ! timeout 60 "$repo/tools/slurm/local-cluster.sh" start "$cluster"; then
  fail "the local Slurm cluster did not start (logs above)"
fi
export SLURM_CONF=$cluster/slurm.conf

# Three small tori (768 vertices each, well under a second of rsym each).
/usr/bin/python3 "$repo/tests/tools/write_torus_manifest.py" "$work" 3
shapes=(tori/torus0 tori/torus1 tori/torus2)

ids=$("$repo/tools/slurm/submit.sh" --tasks 2 --cpus-per-task 1 --rsym "$rsym" \
  "$work/datasets.txt" "$work/results")
array=$(sed -n 's/^array_job=//p' <<<"$ids")
merge=$(sed -n 's/^merge_job=//p' <<<"$ids")
[ -n "$array" ] && [ -n "$merge" ] || fail "submit.sh printed no job ids: $ids"

# field_of JOB NAME: the value of NAME= in `scontrol show job -o JOB` (one line per array task).
field_of() { scontrol show job -o "$1" | grep -o "$2=[^ ]*" | cut -d= -f2; }
deadline=$((SECONDS + 240))
while :; do
  state=$(field_of "$merge" JobState | head -n1)
  case $state in
    COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | PREEMPTED) break ;;
  esac
  [ $SECONDS -lt $deadline ] || { squeue; fail "merge job $merge still $state after 240 s"; }
  sleep 1
done

# Every array task, then the merge.
task_states=$(scontrol show job -o "$array" | grep -o 'JobState=[^ ]* .*ExitCode=[^ ]*' |
  sed -E 's/JobState=([^ ]*).*ExitCode=([^ ]*)/\1 \2/' | sort | uniq -c)
echo "array tasks: $task_states"
[ "$(scontrol show job -o "$array" | wc -l)" -eq 2 ] || fail "expected 2 array tasks"
grep -q '^ *2 COMPLETED 0:0$' <<<"$task_states" || fail "array tasks did not all complete with 0:0"
[ "$state" = COMPLETED ] && [ "$(field_of "$merge" ExitCode)" = 0:0 ] ||
  fail "merge job $merge ended $state, exit $(field_of "$merge" ExitCode)"
for k in 0 1; do
  grep -q "shard $k/2" "$work/results/slurm-logs/rsym-batch-${array}_$k.out" ||
    fail "task $k did not run shard $k/2"
done

RESULTS=$work/results SHAPES="${shapes[*]}" $python - <<'EOF'
import json, os, sys
import h5py

results = os.environ["RESULTS"]
shapes = os.environ["SHAPES"].split()
errors = []

def keys_of(path):
    with open(path) as f:
        return [f"{r['set']}/{r['shape']}" for r in map(json.loads, filter(str.strip, f))]

shard_keys = {}
for k in range(2):
    path = os.path.join(results, f"summary.shard-{k}-of-2.ndjson")
    if not os.path.isfile(path):
        errors.append(f"missing {path}")
        continue
    shard_keys[k] = keys_of(path)
    if not shard_keys[k]:
        errors.append(f"shard {k} processed no shape")
for shape in shapes:
    owners = [k for k, keys in shard_keys.items() if shape in keys]
    if len(owners) != 1:
        errors.append(f"{shape} is in shard summaries {owners}, expected exactly one")
    if not os.path.isfile(os.path.join(results, shape + ".h5")):
        errors.append(f"missing results file {shape}.h5")

merged = keys_of(os.path.join(results, "summary.ndjson"))
if sorted(merged) != sorted(shapes):
    errors.append(f"summary.ndjson has {sorted(merged)}, expected each of {sorted(shapes)} once")

with h5py.File(os.path.join(results, "index.h5"), "r") as index:
    for shape in shapes:
        link = index.get(shape, getlink=True)
        if not isinstance(link, h5py.ExternalLink):
            errors.append(f"index.h5: /{shape} is {type(link).__name__}, expected an external link")
            continue
        target = index.get(shape)  # None when the link does not resolve
        if target is None or "mesh" not in target:
            errors.append(f"index.h5: /{shape} -> {link.filename} does not resolve to a results file")
        elif os.path.realpath(target.file.filename) != os.path.realpath(os.path.join(results, shape + ".h5")):
            errors.append(f"index.h5: /{shape} resolves to {target.file.filename}")

for e in errors:
    print("test_slurm_array: FAIL:", e)
if errors:
    sys.exit(1)
print(f"test_slurm_array: shards {shard_keys}; summary and index cover all {len(shapes)} shapes")
EOF
echo "test_slurm_array: PASS (array job $array, merge job $merge, ${SECONDS}s)"
