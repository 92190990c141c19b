#!/usr/bin/env bash
# The Dockerfile's runtime stage, run without a Docker engine by tools/docker-emulate.py: its
# own RUN/COPY/USER/WORKDIR lines in a chroot of a minimal Debian bookworm, with the rsym of
# this build standing in for the build stage's /src/build/rsym. Then the README's invocation
#   docker run --rm --user UID:GID -v DIR:/data rsym batch /data/datasets.txt -o /data/results
# through the image's ENTRYPOINT (tini), and checks the results. A control copy of the
# Dockerfile without libtbb12 must fail to build, at the stage's `rsym --version` line.
#
#   tests/tools/test_docker_runtime.sh RSYM_BINARY
# Exit 77 (skipped) when not root or the base tarball is missing (tools/docker-emulate.py
# prepare, which .ci/install-deps runs); under CI=true those are failures.
set -euo pipefail
rsym=$(realpath "${1:?usage: $0 RSYM_BINARY}")
repo=$(cd "$(dirname "$0")/../.." && pwd)
emulate=(/usr/bin/python3 "$repo/tools/docker-emulate.py")
cache=${RSYM_TOOLS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/rsym-tools}

skip() {
  if [ "${CI:-}" = true ]; then echo "test_docker_runtime: FAIL: $1 (CI must run it)"; exit 1; fi
  echo "test_docker_runtime: SKIPPED: $1"
  exit 77
}
fail() { echo "test_docker_runtime: FAIL: $*"; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root (chroot and mount namespaces)"
[ -f "$cache/debian-bookworm-minbase.tar" ] || skip "no base tarball; run tools/docker-emulate.py prepare"

work=$(mktemp -d /tmp/rsym-docker-runtime.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/build-stage/src/build"
cp "$rsym" "$work/build-stage/src/build/rsym"

# The control: without libtbb12 the stage must not build.
sed 's/ libtbb12 / /' "$repo/Dockerfile" > "$work/Dockerfile.no-tbb"
if "${emulate[@]}" build "$work/no-tbb" --stage runtime --stage-root "build=$work/build-stage" \
     --dockerfile "$work/Dockerfile.no-tbb" > "$work/no-tbb.log" 2>&1; then
  fail "the runtime stage built without libtbb12"
fi
grep -q "libtbb.so.12: cannot open shared object file" "$work/no-tbb.log" ||
  { cat "$work/no-tbb.log"; fail "the control failed, but not on the missing libtbb"; }
echo "ok: without libtbb12 the stage fails at rsym --version"
rm -rf "$work/no-tbb"

"${emulate[@]}" build "$work/image" --stage runtime --stage-root "build=$work/build-stage" > "$work/build.log" 2>&1 ||
  { cat "$work/build.log"; fail "the runtime stage did not build"; }
echo "ok: the runtime stage builds: $(grep -A1 'RUN /usr/local/bin/rsym --version' "$work/build.log" | tail -n 1)"

# The user's directory belongs to someone else than the image's user 1000, as a host user's would.
data=$work/data
/usr/bin/python3 "$repo/tests/tools/write_torus_manifest.py" "$data" 2 --mesh-prefix /data
chown -R 4321:4321 "$data"
"${emulate[@]}" run "$work/image" --user 4321:4321 --volume "$data:/data" -- \
  batch /data/datasets.txt -o /data/results > "$work/run.log" 2>&1 ||
  { cat "$work/run.log"; fail "rsym batch in the image failed"; }
for shape in torus0 torus1; do
  [ -f "$data/results/tori/$shape.h5" ] || fail "no results/tori/$shape.h5"
done
statuses=$(/usr/bin/python3 -c 'import json, sys; print(" ".join(sorted(json.loads(l)["shape"] + ":" + json.loads(l)["status"] for l in open(sys.argv[1]) if l.strip())))' "$data/results/summary.ndjson")
[ "$statuses" = "torus0:done torus1:done" ] || fail "summary.ndjson says '$statuses', expected both tori done"
[ "$(stat -c %u "$data/results/index.h5")" -eq 4321 ] || fail "results are not owned by the --user"
echo "ok: docker run --user 4321:4321 -v DATA:/data rsym batch /data/datasets.txt -o /data/results"

# As the image's own user 1000, the directory is not writable: a clear error, exit code 4.
set +e
"${emulate[@]}" run "$work/image" --volume "$data:/data" -- batch /data/datasets.txt -o /data/results2 > "$work/run2.log" 2>&1
status=$?
set -e
[ $status -eq 4 ] || { cat "$work/run2.log"; fail "without --user expected exit 4, got $status"; }
echo "ok: without --user on a foreign directory: exit 4, $(grep -m1 'error' "$work/run2.log")"
echo "test_docker_runtime: 4 passed, 0 failed"
