#!/usr/bin/env bash
# Regenerates every figure under docs/figures/ with `rsym detect`, `rsym reclassify` (Fig. 3
# only) and `rsym render` (docs/RENDER.md says which view each one uses). Every figure is at the
# default parameters unless its caption says otherwise.
#   tools/make-figures.sh [RSYM_BINARY]       (default: build/rsym)
# Needs the benchmark data under the data root $DATASETS (default: ../shared/datasets next to
# the checkout, as in datasets.txt), and
# /usr/bin/python3 with h5py to pick the marked vertices of the SFE / pairs figures. Figures of
# fields a results file does not hold (/sfe/embedding, /discrete/pairs: written by the discrete
# stages of `rsym detect`) are reported as pending, not faked.
set -euo pipefail
cd "$(dirname "$0")/.."
RSYM=${1:-build/rsym}
DATASETS=${DATASETS:-$(pwd)/../shared/datasets}
OUT=docs/figures
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
mkdir -p "$OUT"
SIZE=(--width 600 --height 600)
pending=()

# detect NAME INPUT [OPTIONS...]: $SCRATCH/NAME.h5.
detect() {
  local name=$1 input=$2
  shift 2
  "$RSYM" detect -q "$input" -o "$SCRATCH/$name.h5" "$@"
}

# The slippage threshold a results file was classified with (/slippage's attribute).
threshold_of() {
  /usr/bin/python3 -c "import h5py,sys; print(repr(float(h5py.File(sys.argv[1],'r')['/slippage'].attrs['threshold'])))" "$1"
}

# The processed vertex extreme in a direction, among vertices passing a filter (Python
# expressions on the V x 3 array v, e.g. "v[:,0]" and "v[:,1] < v[:,1].mean()").
pick_vertex() {
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import sys, h5py, numpy as np
path, score, keep = sys.argv[1:]
v = h5py.File(path, "r")["/mesh/vertices"][...]
s = np.where(eval(keep), eval(score), -np.inf)
print(int(np.argmax(s)))
PY
}

# The processed vertex of the sample with the most distinct symmetric images (/discrete/pairs),
# or of sample 0 when there are no pairs.
most_paired_vertex() {
  /usr/bin/python3 - "$1" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
samples = f["/samples/vertex"][...]
if "/discrete/pairs" not in f or f["/discrete/pairs/sample"].shape[0] == 0:
    print(int(samples[0])); sys.exit()
p = np.column_stack([f["/discrete/pairs/sample"][...], f["/discrete/pairs/image"][...]]).astype(np.int64)
p = p[p[:, 0] != p[:, 1]]
pairs = np.unique(p, axis=0)
counts = np.bincount(pairs[:, 0], minlength=len(samples))
print(int(samples[int(np.argmax(counts))]))
PY
}

# render NAME FIELD OUTPUT [ARGS...]: a figure, or a pending note when the field is missing.
render() {
  local name=$1 field=$2 output=$3
  shift 3
  local dataset
  case $field in
    sfe) dataset=/sfe/embedding ;;
    pairs) dataset=/discrete/pairs ;;
    *) dataset=/slippage/slippability ;;
  esac
  if ! /usr/bin/python3 -c "import h5py,sys; sys.exit(0 if '$dataset' in h5py.File('$SCRATCH/$name.h5','r') else 1)"; then
    pending+=("$OUT/$output ($name.h5 has no $dataset yet)")
    return
  fi
  "$RSYM" render "$SCRATCH/$name.h5" --field "$field" "${SIZE[@]}" -o "$OUT/$output" "$@"
}

# Fig. 1: the cube at the default threshold: faces (edges included: intrinsically flat)
# 3-slippable, the corners 1-slippable (a rotation about a cone point is an exact isometry).
detect cube builtin:cube
render cube slippability cube-slippability.png --view 35,30

# Fig. 4: slippability per model at the defaults.
detect octopus "$DATASETS/watertight/Meshes/121.off"
render octopus slippability octopus-121-slippability.png --view 35,60
detect cat0 "$DATASETS/tosca_isometric/vtx_5k/cat0.off"
render cat0 slippability cat0-slippability.png --view -60,20

# Fig. 2: octopus 121 at r = 0.1, 0.2, 0.3 R, one run of three scales (slippage only: no
# discrete stages); scale k of the file is the run at that r alone.
detect octopus-scales "$DATASETS/watertight/Meshes/121.off" --radius-fraction 0.1,0.2,0.3 --max-candidates 0
scale=0
for f in 0.1 0.2 0.3; do
  render octopus-scales slippability "octopus-121-slippability-r$f.png" --view 35,60 --scale "$scale"
  scale=$((scale + 1))
done

# Fig. 3: octopus 121 at the default tolerance T, at T / 10 and at T / 100 (reclassified copies
# of the first scale, r = 0.1 R).
T=$(threshold_of "$SCRATCH/octopus-scales.h5")
for divisor in 10 100; do
  "$RSYM" reclassify "$SCRATCH/octopus-scales.h5" -o "$SCRATCH/octopus-t$divisor.h5" \
    --threshold "$(/usr/bin/python3 -c "print(repr($T / $divisor))")" >/dev/null
  render "octopus-t$divisor" slippability "octopus-121-slippability-t$divisor.png" --view 35,60
done

# Fig. 5: SFE distance from a marked point (an arm tip of the octopus, the cat's right front
# paw); the pairs figures mark the sample with the most detected images, and those images.
octopus_tip=$(pick_vertex "$SCRATCH/octopus.h5" "v[:,0]" "v[:,0] == v[:,0]")
cat_paw=$(pick_vertex "$SCRATCH/cat0.h5" "-v[:,2]" "(v[:,1] < v[:,1].mean()) & (v[:,0] > v[:,0].mean())")
render octopus sfe octopus-121-sfe.png --from "$octopus_tip" --view 35,60
render cat0 sfe cat0-sfe.png --from "$cat_paw" --view -60,20
render octopus pairs octopus-121-pairs.png --from "$(most_paired_vertex "$SCRATCH/octopus.h5")" --view 35,60
render cat0 pairs cat0-pairs.png --from "$(most_paired_vertex "$SCRATCH/cat0.h5")" --view -60,20

# Fig. 5 on a shape whose answer is known: the built-in body with 5 identical arms, SFE
# distance from the tip of the arm along +x (default parameters), seen from above.
"$RSYM" detect -q builtin:arms -o "$SCRATCH/arms.h5"
arms_tip=$(pick_vertex "$SCRATCH/arms.h5" "v[:,0]" "v[:,0] == v[:,0]")
render arms sfe arms-sfe.png --from "$arms_tip" --view 0,90

ls -l "$OUT"/*.png
if [ ${#pending[@]} -gt 0 ]; then
  echo "pending (field not in the results file):"
  printf '  %s\n' "${pending[@]}"
fi
