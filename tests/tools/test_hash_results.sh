#!/usr/bin/env bash
# tools/hash-results.py on real result files: a built-in shape detected at 1 and at 2 threads
# gives bitwise identical datasets, and a file with one changed value is told apart.
#
#   tests/tools/test_hash_results.sh RSYM_BINARY
set -euo pipefail
rsym=$(realpath "${1:?usage: $0 RSYM_BINARY}")
repo=$(cd "$(dirname "$0")/../.." && pwd)
hash=(/usr/bin/python3 "$repo/tools/hash-results.py")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The cube: its faces, edges and corners give every stage work (slippage classes, seeds, maps);
# a growth budget of 20,000 samples keeps the run to seconds and still grows a few waves.
shape=builtin:cube
options=(--max-grown-samples 20000)
for threads in 1 2; do
  "$rsym" detect "$shape" -o "$work/t$threads.h5" --threads $threads "${options[@]}" >"$work/log" 2>&1 ||
    { echo "test_hash_results: FAIL: rsym detect at $threads threads"; cat "$work/log"; exit 1; }
done
mv "$work/t1.h5" "$work/one.h5"
mv "$work/t2.h5" "$work/two.h5"
"${hash[@]}" --compare "$work/one.h5" "$work/two.h5"

# Every group the writer writes is hashed.
"${hash[@]}" "$work/one.h5" >"$work/hashes.txt"
for dataset in /mesh/vertices /samples/vertex /geodesics/neighbor /geodesics/direction \
               /slippage/eigenvalues /discrete/candidates/wks_distance /discrete/pairs/sample \
               /discrete/pairs/image /discrete/maps/angle /sfe/embedding; do
  grep -q " $dataset\$" "$work/hashes.txt" || { echo "test_hash_results: FAIL: $dataset not hashed"; exit 1; }
done

# One changed value is a difference, named by its dataset.
cp "$work/one.h5" "$work/changed.h5"
/usr/bin/python3 - "$work/changed.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    d = f["/slippage/eigenvalues"]
    d[0, 0] = d[0, 0] + 1.0
PY
if "${hash[@]}" --compare "$work/one.h5" "$work/changed.h5" >"$work/compare.txt"; then
  echo "test_hash_results: FAIL: a changed eigenvalue compared equal"; exit 1
fi
grep -q "/slippage/eigenvalues: differs" "$work/compare.txt" ||
  { echo "test_hash_results: FAIL: the difference was not named"; cat "$work/compare.txt"; exit 1; }

# --scale K: scale 1 of a two-scale file (one run with its mesh a link to the root's) against
# the run at that r alone, and the Python reader's view of the same scale.
"$rsym" detect "$shape" -o "$work/scales.h5" --radius-fraction 0.3,0.2 --max-candidates 0 >"$work/log" 2>&1 ||
  { echo "test_hash_results: FAIL: rsym detect at two scales"; cat "$work/log"; exit 1; }
"$rsym" detect "$shape" -o "$work/r2.h5" --radius-fraction 0.2 --max-candidates 0 >"$work/log" 2>&1 ||
  { echo "test_hash_results: FAIL: rsym detect at 0.2"; cat "$work/log"; exit 1; }
"${hash[@]}" --scale 1 --compare "$work/scales.h5" "$work/r2.h5" >"$work/compare.txt" ||
  { echo "test_hash_results: FAIL: scale 1 differs from the run at 0.2"; cat "$work/compare.txt"; exit 1; }
grep -q " 0 differ" "$work/compare.txt" || { echo "test_hash_results: FAIL: $(cat "$work/compare.txt")"; exit 1; }
"${hash[@]}" --scale 1 "$work/scales.h5" >"$work/scale1.txt"
grep -q " /mesh/vertices$" "$work/scale1.txt" ||
  { echo "test_hash_results: FAIL: scale 1 does not hash the linked /mesh"; exit 1; }
if "${hash[@]}" --scale 0 --compare "$work/scales.h5" "$work/r2.h5" >/dev/null; then
  echo "test_hash_results: FAIL: scale 0 (r = 0.3 R) compared equal to the run at 0.2"; exit 1
fi
/usr/bin/python3 - "$repo/tools" "$work/scales.h5" "$work/r2.h5" <<'PY' || exit 1
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import rsym_results
assert rsym_results.scale_count(sys.argv[2]) == 2 and rsym_results.scale_count(sys.argv[3]) == 1
with rsym_results.open(sys.argv[2], 1) as a, rsym_results.open(sys.argv[3]) as b:
    assert np.array_equal(a.slippability, b.slippability) and np.array_equal(a.vertices, b.vertices)
    assert np.array_equal(a.samples_input_vertex, b.samples_input_vertex)
try:
    rsym_results.open(sys.argv[2], 2)
    sys.exit("test_hash_results: FAIL: rsym_results opened a scale the file does not have")
except ValueError as e:
    assert "not scale 2" in str(e), e
PY
echo "test_hash_results: 1 and 2 threads identical on $shape; a changed value is found; scale 1 of a two-scale file is the run at its r"
