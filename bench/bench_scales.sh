#!/usr/bin/env bash
# Several scales in one run against one run per scale (docs/SCALING.md, "Several scales in one
# run"): `rsym detect MESH --radius-fraction F1,F2,..` against `rsym detect MESH
# --radius-fraction Fi` for every Fi in turn, on the same mesh, alternating the two in rounds so
# that drifting machine load spreads over both. Prints every round's wall seconds, the medians
# and their ratio (one run / separate runs), and checks that each scale of the one file equals
# its separate run (tools/hash-results.py; created_utc, command_line and /timing excluded).
# Run it from a Release build on an otherwise idle machine.
#
# Usage: bench/bench_scales.sh [--rsym build/rsym] [--repeats 3] [--fractions 0.1,0.2,0.3] MESH
#        [-- detect options...]
set -euo pipefail

rsym=build/rsym repeats=3 fractions=0.1,0.2,0.3
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rsym) rsym=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --fractions) fractions=$2; shift 2 ;;
    --) shift; break ;;
    -*) echo "bench_scales.sh: unknown option $1" >&2; exit 2 ;;
    *) mesh=$1; shift ;;
  esac
done
extra=("$@")
[[ -n "${mesh:-}" ]] || { echo "usage: bench/bench_scales.sh [--rsym R] [--repeats N] [--fractions LIST] MESH [-- options]" >&2; exit 2; }
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
IFS=, read -r -a scales <<< "$fractions"

seconds() { local start end; start=$(date +%s.%N); "$@" > /dev/null; end=$(date +%s.%N); echo "$end - $start" | bc -l; }
one_run() { "$rsym" detect -q "$mesh" --radius-fraction "$fractions" "${extra[@]}" -o "$work/all.h5"; }
separate_runs() {
  for f in "${scales[@]}"; do "$rsym" detect -q "$mesh" --radius-fraction "$f" "${extra[@]}" -o "$work/r$f.h5"; done
}

one=() separate=()
for ((round = 1; round <= repeats; ++round)); do
  one+=("$(seconds one_run)")
  separate+=("$(seconds separate_runs)")
  printf 'round %d: one run %.2f s, separate runs %.2f s\n' "$round" "${one[-1]}" "${separate[-1]}"
done
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
m_one=$(median "${one[@]}") m_separate=$(median "${separate[@]}")
printf 'median: one run of %d scales %.2f s, %d separate runs %.2f s, ratio %.3f\n' "${#scales[@]}" "$m_one" \
  "${#scales[@]}" "$m_separate" "$(echo "$m_one / $m_separate" | bc -l)"

status=0
for k in "${!scales[@]}"; do
  if /usr/bin/python3 "$here/tools/hash-results.py" --scale "$k" --compare "$work/all.h5" "$work/r${scales[k]}.h5" > /dev/null; then
    echo "scale $k (radius fraction ${scales[k]}): identical to its separate run"
  else
    echo "scale $k (radius fraction ${scales[k]}): DIFFERS from its separate run"; status=1
  fi
done
exit $status
