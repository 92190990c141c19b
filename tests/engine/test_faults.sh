#!/usr/bin/env bash
# Fault tests of the rsym command line (docs/FAULTS.md lists which fault each part covers):
#   disk-full    a full file system (a 64 KiB tmpfs): exit 4, no temporary left, no crash
#   concurrent   two detects writing one -o at once: each ends cleanly, the file is whole
#   same-file    -o naming an input is refused by every command that takes -o
#   special      a FIFO or /dev/zero as input never blocks and is refused
#   signals      SIGINT/SIGTERM/SIGHUP during detect, render, export, reclassify: exit 130 and
#                no temporary, or (if the run finished first) exit 0 and a complete file
#   coarse       a tetrahedron and an 8-vertex cube (coarser than r) run, and their files read
#   corrupt      damaged results files (NaN, short datasets, bad indices, huge declared
#                shapes, an unknown format_version): exit 3, one line naming file and dataset
#
#   tests/engine/test_faults.sh PART RSYM_BINARY
# Exit codes: 0 pass, 1 fail, 77 skipped (disk-full cannot mount a tmpfs here; corrupt without h5py).
set -uo pipefail
part=${1:?usage: $0 PART RSYM_BINARY}
rsym=$(realpath "${2:?usage: $0 PART RSYM_BINARY}")
python=/usr/bin/python3
mesh=/work/shared/datasets/watertight/Meshes/121.off
work=$(mktemp -d)
mounted=""
cleanup() {
  [ -n "$mounted" ] && umount "$mounted" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "test_faults $part: FAIL: $*"; exit 1; }
skip() { echo "test_faults $part: SKIPPED: $*"; exit 77; }
no_temporaries() {
  local left
  left=$(find "$1" -name '*.tmp*' | head -1)
  [ -z "$left" ] || fail "temporary left: $left"
}
# Runs "$@" with stderr in $work/err; sets rc.
run() { "$@" >"$work/out" 2>"$work/err"; rc=$?; }
# A whole results file: h5py opens it and its CSR offsets end at the table's length.
check_complete() {
  "$python" - "$1" <<'PY' || fail "$1 is not a complete results file"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
assert f["geodesics/offsets"][-1] == f["geodesics/neighbor"].shape[0]
assert f["slippage/slippability"].shape[0] == f["samples/vertex"].shape[0]
PY
}
[ -f "$mesh" ] || mesh=builtin:cube

case "$part" in
disk-full)
  mkdir -p "$work/full"
  mount -t tmpfs -o size=64k tmpfs "$work/full" 2>/dev/null || skip "cannot mount a tmpfs (not root?)"
  mounted="$work/full"
  # Full during the writing: the first datasets fit, a later one does not.
  run "$rsym" detect -q builtin:cube --max-candidates 0 -o "$work/full/out.h5"
  [ "$rc" = 4 ] || fail "detect on a file system that fills up: exit $rc (want 4): $(cat "$work/err")"
  grep -q "rsym: error: $work/full/out.h5: .*No space left on device" "$work/err" || fail "message: $(cat "$work/err")"
  [ "$(wc -l <"$work/err" | tr -d ' ')" -le 2 ] || fail "more than the error line: $(cat "$work/err")"
  no_temporaries "$work/full"
  [ ! -e "$work/full/out.h5" ] || fail "out.h5 written"
  # Full in the middle of the geodesic rows, which the writer streams from whichever worker
  # thread is free: still one error line, no HDF5 diagnostics.
  mkdir -p "$work/full2"
  mount -t tmpfs -o size=2m tmpfs "$work/full2" 2>/dev/null || skip "cannot mount a second tmpfs"
  run "$rsym" detect -q builtin:cube --max-candidates 0 -o "$work/full2/out.h5"
  umount "$work/full2"
  [ "$rc" = 4 ] || fail "detect filling the disk during the rows: exit $rc (want 4): $(cat "$work/err")"
  grep -q "rsym: error: $work/full2/out.h5: dataset /geodesics/.*No space left on device" "$work/err" ||
    fail "message: $(cat "$work/err")"
  [ "$(wc -l <"$work/err" | tr -d ' ')" -le 2 ] || fail "more than the error line: $(head -c 600 "$work/err")"
  # Full from the start: even creating the file fails.
  dd if=/dev/zero of="$work/full/fill" bs=1k count=64 2>/dev/null
  run "$rsym" detect -q builtin:cube --max-candidates 0 -o "$work/full/out.h5"
  [ "$rc" = 4 ] || fail "detect on a full file system: exit $rc (want 4): $(cat "$work/err")"
  no_temporaries "$work/full"
  ;;
concurrent)
  "$rsym" detect -q "$mesh" --max-candidates 0 -o "$work/same.h5" >"$work/a.out" 2>&1 &
  a=$!
  "$rsym" detect -q "$mesh" --max-candidates 0 -o "$work/same.h5" >"$work/b.out" 2>&1 &
  b=$!
  wait $a; ra=$?
  wait $b; rb=$?
  for r in $ra $rb; do [ "$r" = 0 ] || [ "$r" = 4 ] || fail "exit $r: $(cat "$work/a.out" "$work/b.out")"; done
  [ "$ra" = 0 ] || [ "$rb" = 0 ] || fail "neither run finished: $(cat "$work/a.out" "$work/b.out")"
  check_complete "$work/same.h5"
  no_temporaries "$work"
  ;;
same-file)
  cp "$(dirname "$0")/../../README.md" "$work/in.off" 2>/dev/null || echo "OFF" >"$work/in.off"
  "$rsym" detect -q builtin:cube --max-candidates 0 -o "$work/r.h5" >/dev/null 2>&1 || fail "setup detect"
  before=$(sha256sum "$work/r.h5")
  ln -s r.h5 "$work/link.h5"
  for cmd in "detect $work/in.off -o $work/./in.off" "export $work/r.h5 -o $work/link.h5" \
             "render $work/r.h5 -o $work/r.h5" "reclassify $work/r.h5 --threshold 1e-3 -o $work/link.h5"; do
    run "$rsym" $cmd
    [ "$rc" = 3 ] || fail "rsym $cmd: exit $rc (want 3)"
    grep -q "same file as the input" "$work/err" || fail "rsym $cmd: $(cat "$work/err")"
    [ "$(wc -l <"$work/err" | tr -d ' ')" = 1 ] || fail "rsym $cmd: more than one line"
  done
  [ "$before" = "$(sha256sum "$work/r.h5")" ] || fail "the input was changed"
  ;;
special)
  mkfifo "$work/fifo.off" "$work/fifo.h5"
  for cmd in "detect $work/fifo.off -o $work/x.h5" "detect /dev/zero -o $work/x.h5" \
             "export $work/fifo.h5 -o $work/x.ply" "render /dev/zero -o $work/x.png" \
             "reclassify $work/fifo.h5 --threshold 1 -o $work/y.h5"; do
    run timeout 20 "$rsym" $cmd
    [ "$rc" = 3 ] || fail "rsym $cmd: exit $rc (want 3; 124 means it blocked)"
    grep -q "not a regular file" "$work/err" || fail "rsym $cmd: $(cat "$work/err")"
  done
  ;;
signals)
  "$rsym" detect -q "$mesh" --max-candidates 0 -o "$work/r.h5" >/dev/null 2>&1 || fail "setup detect"
  # Starts "$@", sends $signal once the output's temporary exists (or after a while if it never
  # shows), and checks the two acceptable ends.
  interrupt() {
    local signal=$1 out=$2
    shift 2
    "$@" >"$work/out" 2>"$work/err" &
    local pid=$! i
    for i in $(seq 1 400); do
      compgen -G "$out.tmp.*" >/dev/null && break
      kill -0 $pid 2>/dev/null || break
      sleep 0.05
    done
    kill -s "$signal" $pid 2>/dev/null
    wait $pid; rc=$?
    if [ "$rc" = 130 ]; then
      grep -q "interrupted: $out not written" "$work/err" || fail "$* ($signal): message $(cat "$work/err")"
      no_temporaries "$work"
      interrupted=$((interrupted + 1))
    else
      [ "$rc" = 0 ] || fail "$* ($signal): exit $rc: $(cat "$work/err")"
      [ -s "$out" ] || fail "$* ($signal): exit 0 without $out"
    fi
  }
  interrupted=0
  for signal in INT TERM HUP; do
    rm -f "$work/d.h5"
    interrupt $signal "$work/d.h5" "$rsym" detect -q "$mesh" -o "$work/d.h5"
    [ "$rc" = 130 ] || [ ! -e "$work/d.h5" ] || check_complete "$work/d.h5"
  done
  interrupt INT "$work/big.png" "$rsym" render "$work/r.h5" --width 4096 --height 4096 -o "$work/big.png"
  interrupt INT "$work/r.ply" "$rsym" export "$work/r.h5" -o "$work/r.ply"
  interrupt INT "$work/c.h5" "$rsym" reclassify "$work/r.h5" --threshold 1e-3 -o "$work/c.h5"
  [ "$rc" = 130 ] || check_complete "$work/c.h5"
  interrupt TERM "$work/r.h5" "$rsym" reclassify "$work/r.h5" --threshold 1e-3 --in-place
  check_complete "$work/r.h5"  # in place: the original or the relabelled copy, never a file without classes
  [ "$interrupted" -ge 3 ] || fail "only $interrupted of the runs were interrupted"
  ;;
coarse)
  printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$work/tet.off"
  printf 'OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n%s' \
    "$(printf '3 %s\n' '0 2 1' '0 3 2' '4 5 6' '4 6 7' '0 1 5' '0 5 4' '1 2 6' '1 6 5' '2 3 7' '2 7 6' '3 0 4' '3 4 7')" \
    >"$work/cube8.off"
  for shape in tet cube8; do
    run "$rsym" detect -q "$work/$shape.off" -o "$work/$shape.h5"
    [ "$rc" = 0 ] || fail "detect $shape: exit $rc: $(cat "$work/err")"
    run "$rsym" export "$work/$shape.h5" -o "$work/$shape.ply"
    [ "$rc" = 0 ] || fail "export $shape: exit $rc: $(cat "$work/err")"
  done
  ;;
corrupt)
  "$python" -c 'import h5py' 2>/dev/null || skip "no h5py"
  "$rsym" detect -q builtin:cube -o "$work/r.h5" >/dev/null 2>&1 || fail "setup detect"
  # name | python edit of f | dataset or text the message must name
  while IFS='|' read -r name edit expect; do
    cp "$work/r.h5" "$work/$name.h5"
    "$python" - "$work/$name.h5" "$edit" <<'PY' || fail "$name: cannot make the file"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r+")
exec(sys.argv[2])
f.close()
PY
    for cmd in "export $work/$name.h5 -o $work/x.ply" "reclassify $work/$name.h5 --threshold 1e-3 -o $work/y.h5"; do
      run "$rsym" $cmd
      [ "$rc" = 3 ] || fail "$name: rsym $cmd: exit $rc (want 3): $(cat "$work/err")"
      grep -q "^rsym: error: $work/$name.h5: .*$expect" "$work/err" || fail "$name: rsym $cmd: $(cat "$work/err")"
      [ "$(wc -l <"$work/err" | tr -d ' ')" = 1 ] || fail "$name: more than one line: $(cat "$work/err")"
    done
  done <<'CASES'
nan-vertex|v = f["mesh/vertices"]; a = v[...]; a[0, 1] = np.nan; v[...] = a|/mesh/vertices has a non-finite value
nan-eigenvalue|v = f["slippage/eigenvalues"]; a = v[...]; a[3, 0] = np.nan; v[...] = a|/slippage/eigenvalues has a non-finite value at row 3 (a disk of enough samples)
inf-eigenvalue|v = f["slippage/eigenvalues"]; a = v[...]; a[3, 0] = np.inf; v[...] = a|/slippage/eigenvalues has a non-finite value
short-eigenvalues|a = f["slippage/eigenvalues"][:-5]; del f["slippage/eigenvalues"]; f["slippage/eigenvalues"] = a|/slippage/eigenvalues is not
short-disk-size|a = f["slippage/disk_size"][:-1]; del f["slippage/disk_size"]; f["slippage/disk_size"] = a|/slippage/disk_size has
bad-face|v = f["mesh/faces"]; a = v[...]; a[2, 2] = 1 << 30; v[...] = a|/mesh/faces has vertex index
bad-sample|v = f["samples/vertex"]; a = v[...]; a[0] = -7; v[...] = a|/samples/vertex has vertex index
huge|del f["mesh/vertices"]; f.create_dataset("mesh/vertices", shape=(1 << 36, 3), dtype="f8", chunks=(65536, 3))|dataset /mesh/vertices stores 0 of its 1048576 chunks
short-pair-column|a = f["discrete/pairs/image"][:-1]; del f["discrete/pairs/image"]; f["discrete/pairs/image"] = a|/discrete/pairs/image has
float-pair-map|n = len(f["discrete/pairs/map"]); del f["discrete/pairs/map"]; f["discrete/pairs/map"] = np.full(n, 1e9)|/discrete/pairs/map entry 0 is
version-1|f.attrs["format_version"] = np.int64(1)|format_version 1 is not one this rsym reads (2, 3)
CASES
  ;;
*) fail "unknown part $part" ;;
esac
echo "test_faults $part: ok"
