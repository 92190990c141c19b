#!/usr/bin/env bash
# Configures and builds rsym (Release, -O3) into build/ with ninja and ccache.
set -euo pipefail
cd "$(dirname "$0")/.."
# Paths relative to the checkout in ccache's hashes, and no locale variables in them, so that
# another checkout, or the Dockerfile's build stage at /src with its own environment
# (tools/container-check.sh), hits the same entries.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-locale}
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
