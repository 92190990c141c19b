#!/usr/bin/env bash
# Lints the Dockerfile with dockerfile-utils (npm), at the version pinned in
# tools/dockerfile-lint/package-lock.json. Any error or warning fails the check.
#
#   tools/lint-dockerfile.sh [DOCKERFILE]      # default: the repository's Dockerfile
#   tools/lint-dockerfile.sh --install         # only install the linter (CI's install step)
#
# The linter is installed with `npm ci` into a cache outside the repository
# (RSYM_TOOLS_CACHE, default ${XDG_CACHE_HOME:-$HOME/.cache}/rsym-tools), once per pinned
# lock file. Exit codes: 0 clean, 1 lint problems or a failed install, 77 npm is not installed
# (CTest reports the test as skipped). Under CI=true a missing npm is a failure, not a skip,
# because .ci/install-deps installs it.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
pin_dir=$repo/tools/dockerfile-lint
cache=${RSYM_TOOLS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/rsym-tools}
# One install directory per lock file content, so changing the pin installs afresh.
lock_hash=$(sha256sum "$pin_dir/package-lock.json" | cut -c1-16)
prefix=$cache/dockerfile-lint-$lock_hash
linter=$prefix/node_modules/.bin/dockerfile-utils

install_linter() {
  if ! command -v npm >/dev/null || ! command -v node >/dev/null; then
    if [ "${CI:-}" = true ]; then
      echo "lint-dockerfile: npm/node not found, but CI must lint (.ci/install-deps installs them)" >&2
      exit 1
    fi
    echo "lint-dockerfile: SKIPPED: npm/node not found (apt-get install nodejs npm)" >&2
    exit 77
  fi
  [ -x "$linter" ] && return 0
  mkdir -p "$prefix"
  cp "$pin_dir/package.json" "$pin_dir/package-lock.json" "$prefix/"
  (cd "$prefix" && npm ci --no-audit --no-fund --loglevel=error >/dev/null) || {
    echo "lint-dockerfile: npm ci of the pinned linter failed in $prefix" >&2
    exit 1
  }
}

if [ "${1:-}" = "--install" ]; then
  install_linter
  echo "lint-dockerfile: $("$linter" --version)"
  exit 0
fi

dockerfile=${1:-$repo/Dockerfile}
install_linter
set +e
report=$("$linter" lint "$dockerfile" 2>&1)
status=$?
set -e
if [ $status -ne 0 ] || [ -n "$report" ]; then
  echo "$report"
  echo "lint-dockerfile: $dockerfile has problems (exit $status); errors and warnings both fail" >&2
  exit 1
fi
echo "lint-dockerfile: $dockerfile is clean ($("$linter" --version))"
