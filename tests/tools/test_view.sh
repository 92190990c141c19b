#!/usr/bin/env bash
# `rsym view` in a headless browser (tests/tools/test_view.py). Skips (77) when Debian's
# chromium or python3-h5py is missing, unless CI=true.
#
#   tests/tools/test_view.sh RSYM_BINARY
set -euo pipefail
rsym=$(realpath "${1:?usage: $0 RSYM_BINARY}")
repo=$(cd "$(dirname "$0")/../.." && pwd)
skip() {
  echo "test_view: $1 (.ci/install-deps installs it)"
  [ "${CI:-}" = "true" ] && exit 1
  exit 77
}
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || skip "chromium missing"
/usr/bin/python3 -c "import h5py, numpy" 2>/dev/null || skip "python3-h5py or python3-numpy missing"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$repo/tests/tools/test_view.py" "$rsym" "$chromium" "$work"
