#!/usr/bin/env bash
# Builds the Dockerfile with a real container engine (podman, runtime runc) and runs the image:
#   1. `podman build` of the whole Dockerfile: the build stage compiles rsym and runs its test
#      suite, the runtime stage installs the runtime libraries and runs `rsym --version`;
#   2. a control: the runtime stage from a copy of the Dockerfile without libtbb12 must fail,
#      at `rsym --version`, on the missing libtbb.so.12;
#   3. `detect builtin:cube -o /data/cube.h5` as a non-root --user on a mounted directory that
#      user owns: the file must be HDF5 with /slippage, owned by that user;
#   4. `batch /data/datasets.txt -o /data/results` (docs/DOCKER.md's invocation) on two tori;
#   5. the same without --user (the image's own uid 1000 on a foreign directory): exit 4;
#   6. `podman kill -s INT` during a longer detect: exit code 130 through tini, and no file
#      (neither the result nor its temporary) left in the mounted directory.
#   tools/container-check.sh             (as root; .ci/install-deps installs podman and runc;
#                                        .ci/run runs it after the test suite)
#   tools/container-check.sh --no-build  checks 3-6 on the image an earlier run left
#   RSYM_IMAGE_TESTS=unit tools/container-check.sh   the build stage runs only the kernels and
#                                        io tests (the Dockerfile's RSYM_IMAGE_TESTS; .ci/run)
# No registry is used: debian:bookworm and debian:bookworm-slim are both the minimal bookworm
# that tools/docker-emulate.py prepare makes with debootstrap (run by .ci/install-deps), imported
# into podman. apt-get inside the build runs with --network host. The image stays in podman's
# store as localhost/rsym:check, so a second run reuses the layers whose inputs did not change.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cache=${RSYM_TOOLS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/rsym-tools}
tarball=$cache/debian-bookworm-minbase.tar
image=localhost/rsym:check

fail() { echo "container-check: FAIL: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "needs root (podman with runc, as this machine runs it)"
command -v podman >/dev/null || fail "podman not installed (.ci/install-deps)"
command -v runc >/dev/null || fail "runc not installed (.ci/install-deps)"
[ -f "$tarball" ] || fail "no $tarball (tools/docker-emulate.py prepare)"

work=$(mktemp -d /tmp/rsym-container-check.XXXXXX)
containers=()
cleanup() {
  for c in "${containers[@]}"; do podman rm -f "$c" >/dev/null 2>&1 || true; done
  rm -rf "$work"
}
trap cleanup EXIT
# podman's defaults fail on these machines: crun does not support their hybrid cgroups, and
# the default ulimits cannot be set (setrlimit RLIMIT_NOFILE: Operation not permitted).
cat > "$work/containers.conf" <<'CONF'
[containers]
default_ulimits = []
[engine]
runtime = "runc"
CONF
export CONTAINERS_CONF=$work/containers.conf
started=$(date +%s)
step() { echo "container-check: [$(( $(date +%s) - started )) s] $*"; }

step "importing $tarball as debian:bookworm and debian:bookworm-slim"
podman import --quiet "$tarball" localhost/rsym-base:bookworm >/dev/null
podman tag localhost/rsym-base:bookworm docker.io/library/debian:bookworm docker.io/library/debian:bookworm-slim

build=(podman build --pull=never --network host --build-arg "RSYM_IMAGE_TESTS=${RSYM_IMAGE_TESTS:-all}")
# The host's compiler cache, lent read-only to the build stage (the Dockerfile's CCACHE_DIR and
# CCACHE_READONLY arguments): after tools/build.sh has compiled the same sources, the stage's
# compiles are cache hits, and it still links rsym and runs the test suite itself.
ccache_dir=$(ccache --get-config cache_dir 2>/dev/null || true)
if [ -n "$ccache_dir" ] && [ -d "$ccache_dir" ]; then
  build+=(--volume "$ccache_dir:/ccache:ro" --build-arg CCACHE_DIR=/ccache --build-arg CCACHE_READONLY=true)
fi
if [ "${1:-}" = --no-build ]; then
  podman image exists "$image" || fail "--no-build: no $image yet"
  echo "container-check: --no-build: checks 1 and 2 skipped, using $image"
else
  step "podman build (the build stage compiles rsym and runs its tests)"
  "${build[@]}" -t "$image" "$repo" > "$work/build.log" 2>&1 ||
    { tail -n 80 "$work/build.log"; fail "podman build failed (log above)"; }
  echo "ok: podman build of the Dockerfile: $(grep -A1 'RUN /usr/local/bin/rsym --version' "$work/build.log" | tail -n 1)"
  grep -E "^(100% tests passed|Total Test time)" "$work/build.log" | sed 's/^/container-check: in the build stage: /' || true

  step "control: the runtime stage without libtbb12"
  sed 's/ libtbb12 / /' "$repo/Dockerfile" > "$work/Dockerfile.no-tbb"
  if "${build[@]}" --target runtime -f "$work/Dockerfile.no-tbb" -t localhost/rsym:no-tbb "$repo" \
       > "$work/no-tbb.log" 2>&1; then
    podman rmi localhost/rsym:no-tbb >/dev/null 2>&1 || true
    fail "the runtime stage built without libtbb12"
  fi
  grep -q "libtbb.so.12: cannot open shared object file" "$work/no-tbb.log" ||
    { tail -n 40 "$work/no-tbb.log"; fail "the control failed, but not on the missing libtbb"; }
  echo "ok: without libtbb12 the runtime stage fails at rsym --version"
fi

# The mounted directory belongs to a user other than the image's 1000, as a host user's would.
data=$work/data
mkdir -p "$data"
/usr/bin/python3 "$repo/tests/tools/write_torus_manifest.py" "$data" 2 --mesh-prefix /data
chown -R 4321:4321 "$data"
run=(podman run --rm -v "$data:/data")

step "detect builtin:cube as --user 4321:4321"
"${run[@]}" --user 4321:4321 "$image" detect builtin:cube -o /data/cube.h5 --max-candidates 0 --quiet \
  > "$work/cube.log" 2>&1 || { cat "$work/cube.log"; fail "rsym detect builtin:cube in the container failed"; }
[ -f "$data/cube.h5" ] || fail "no cube.h5 in the mounted directory"
/usr/bin/python3 - "$data/cube.h5" <<'PY' || fail "cube.h5 is not an HDF5 results file with /slippage"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f["slippage/eigenvalues"].shape[0] == f["samples/vertex"].shape[0] > 0
PY
[ "$(stat -c %u "$data/cube.h5")" -eq 4321 ] || fail "cube.h5 is not owned by the --user"
echo "ok: detect builtin:cube -o /data/cube.h5 as uid 4321: HDF5 with /slippage, owned by 4321"

step "batch /data/datasets.txt as --user 4321:4321"
"${run[@]}" --user 4321:4321 "$image" batch /data/datasets.txt -o /data/results > "$work/batch.log" 2>&1 ||
  { cat "$work/batch.log"; fail "rsym batch in the container failed"; }
statuses=$(/usr/bin/python3 -c 'import json, sys; print(" ".join(sorted(json.loads(l)["shape"] + ":" + json.loads(l)["status"] for l in open(sys.argv[1]) if l.strip())))' "$data/results/summary.ndjson")
[ "$statuses" = "torus0:done torus1:done" ] || fail "summary.ndjson says '$statuses', expected both tori done"
[ "$(stat -c %u "$data/results/index.h5")" -eq 4321 ] || fail "results are not owned by the --user"
echo "ok: batch /data/datasets.txt -o /data/results: both tori done, owned by 4321"

step "batch without --user on the foreign directory"
set +e
"${run[@]}" "$image" batch /data/datasets.txt -o /data/results2 > "$work/batch2.log" 2>&1
status=$?
set -e
[ $status -eq 4 ] || { cat "$work/batch2.log"; fail "without --user expected exit 4, got $status"; }
echo "ok: without --user: exit 4, $(grep -m1 'error' "$work/batch2.log")"

step "podman kill -s INT during detect builtin:arms"
name=rsym-check-$$
containers+=("$name")
podman run -d --name "$name" --user 4321:4321 -v "$data:/data" "$image" \
  detect builtin:arms -o /data/arms.h5 >/dev/null
# Interrupted mid-run: after the shape is built and the stages are under way.
sleep 5
[ "$(podman inspect -f '{{.State.Running}}' "$name")" = true ] ||
  { podman logs "$name"; fail "detect builtin:arms ended before the signal"; }
podman kill -s INT "$name" >/dev/null
status=$(podman wait "$name")
podman logs "$name" > "$work/arms.log" 2>&1 || true
[ "$status" -eq 130 ] || { cat "$work/arms.log"; fail "after SIGINT expected exit 130, got $status"; }
leftovers=$(cd "$data" && ls -A | grep -E '^arms' || true)
[ -z "$leftovers" ] || fail "SIGINT left files in the mounted directory: $leftovers"
echo "ok: podman kill -s INT: exit 130, no arms.h5 or arms.h5.tmp in the mounted directory"
step "all checks passed"
