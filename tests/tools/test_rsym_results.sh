#!/usr/bin/env bash
# tools/rsym_results.py on a real results file (tests/tools/test_rsym_results.py). Skips (77)
# when Debian's python3-h5py or python3-numpy is missing, unless CI=true.
#
#   tests/tools/test_rsym_results.sh RSYM_BINARY
set -euo pipefail
rsym=$(realpath "${1:?usage: $0 RSYM_BINARY}")
repo=$(cd "$(dirname "$0")/../.." && pwd)
if ! /usr/bin/python3 -c "import h5py, numpy" 2>/dev/null; then
  echo "test_rsym_results: python3-h5py or python3-numpy missing (.ci/install-deps installs them)"
  [ "${CI:-}" = "true" ] && exit 1
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$repo/tests/tools/test_rsym_results.py" "$rsym" "$work"
