#!/usr/bin/env bash
# The Dockerfile checks, on the real files and on copies with one drift each, so that a check
# that stopped catching its case fails here.
#   tests/tools/test_dockerfile_checks.sh packages RSYM_BINARY   # tools/check-dockerfile-packages.py
#   tests/tools/test_dockerfile_checks.sh lint                   # tools/lint-dockerfile.sh
# Exit 77 (skipped) only from the lint, when npm is absent outside CI.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d /tmp/rsym-dockerfile-checks.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
checks=0

# A copy of the files the checker reads, at $work/repo, with the tools alongside.
fresh_copy() {
  rm -rf "$work/repo"
  mkdir -p "$work/repo/.ci" "$work/repo/tools"
  cp "$repo/Dockerfile" "$work/repo/"
  cp "$repo/.ci/install-deps" "$work/repo/.ci/"
  cp -r "$repo/tools/dockerfile-lint" "$repo/tools/lint-dockerfile.sh" "$repo/tools/check-dockerfile-packages.py" "$work/repo/tools/"
  (cd "$repo" && find . -name CMakeLists.txt -not -path './build*' -not -path './.git/*' -exec cp --parents {} "$work/repo/" \;)
}

# expect_failure DESCRIPTION EXPECTED_TEXT COMMAND...: the command must fail and print the text.
expect_failure() {
  local description=$1 text=$2
  shift 2
  checks=$((checks + 1))
  set +e
  output=$("$@" 2>&1)
  status=$?
  set -e
  if [ $status -ne 0 ] && grep -qF -- "$text" <<<"$output"; then
    echo "ok: $description"
  else
    echo "FAIL: $description (exit $status, expected a failure mentioning '$text'):"
    echo "$output"
    failures=$((failures + 1))
  fi
}
expect_success() {
  local description=$1
  shift
  checks=$((checks + 1))
  if output=$("$@" 2>&1); then
    echo "ok: $description"; echo "$output" | tail -n 1
  else
    echo "FAIL: $description:"; echo "$output"
    failures=$((failures + 1))
  fi
}

case ${1:?usage: $0 packages RSYM_BINARY | lint} in
packages)
  binary=${2:?usage: $0 packages RSYM_BINARY}
  checker=(/usr/bin/python3 "$work/repo/tools/check-dockerfile-packages.py" --repo "$work/repo")
  fresh_copy
  expect_success "the repository's Dockerfile covers the build and the binary's libraries" "${checker[@]}" --binary "$binary"
  expect_success "the same without a binary, from the find_package() map" "${checker[@]}"

  fresh_copy
  sed -i 's/ libtbb12 / /' "$work/repo/Dockerfile"
  expect_failure "runtime stage without libtbb12 (ldd + dpkg -S)" "libtbb12 (libtbb.so.12" "${checker[@]}" --binary "$binary"
  expect_failure "runtime stage without libtbb12 (map)" "libtbb12 (find_package(TBB)" "${checker[@]}"

  fresh_copy
  sed -i '/^FROM debian:bookworm AS build/,/^FROM/ s/ libhdf5-dev / /' "$work/repo/Dockerfile"
  expect_failure "build stage without libhdf5-dev" "libhdf5-dev: in .ci/install-deps but not installed in the Dockerfile's build stage" "${checker[@]}"

  fresh_copy
  sed -i 's/^  build-essential cmake ninja-build ccache /  build-essential cmake ninja-build ccache gfortran /' "$work/repo/.ci/install-deps"
  expect_failure "install-deps gains a package the image lacks" "gfortran: in .ci/install-deps" "${checker[@]}"

  fresh_copy
  echo 'find_package(GSL REQUIRED)' >> "$work/repo/CMakeLists.txt"
  expect_failure "an unmapped find_package()" "find_package(GSL) in CMakeLists.txt: no Debian package" "${checker[@]}"

  fresh_copy
  sed -i 's/ libcgal-dev / /' "$work/repo/Dockerfile" "$work/repo/.ci/install-deps"
  expect_failure "find_package(CGAL) without libcgal-dev anywhere" "find_package(CGAL) in CMakeLists.txt needs libcgal-dev, which the build stage lacks" "${checker[@]}"

  fresh_copy
  sed -i '/^COPY engine\/ engine\//d' "$work/repo/Dockerfile"
  expect_failure "the build stage without engine/" "engine (named in CMakeLists.txt) is not copied into the build stage" "${checker[@]}"

  fresh_copy
  sed -i 's/ libgmp10 / libgmp10 libhdf5-dev /' "$work/repo/Dockerfile"
  expect_failure "a -dev package in the runtime stage" "libhdf5-dev: a -dev package in the slim runtime stage" "${checker[@]}"
  ;;
lint)
  set +e
  bash "$repo/tools/lint-dockerfile.sh" --install >/dev/null
  status=$?
  set -e
  [ $status -ne 77 ] || { echo "test_dockerfile_checks: SKIPPED: npm is not installed"; exit 77; }
  [ $status -eq 0 ] || { echo "test_dockerfile_checks: FAIL: installing the pinned linter failed"; exit 1; }
  expect_success "the repository's Dockerfile lints clean" bash "$repo/tools/lint-dockerfile.sh"
  fresh_copy
  printf 'FROM debian:bookworm AS runtime\nexpose eighty\n' >> "$work/repo/Dockerfile"
  expect_failure "a duplicate stage name and a bad EXPOSE fail the lint" "duplicate name runtime" \
    bash "$repo/tools/lint-dockerfile.sh" "$work/repo/Dockerfile"
  fresh_copy
  printf 'MAINTAINER someone\n' >> "$work/repo/Dockerfile"
  expect_failure "a warning alone (deprecated MAINTAINER) fails the lint" "MAINTAINER has been deprecated" \
    bash "$repo/tools/lint-dockerfile.sh" "$work/repo/Dockerfile"
  ;;
*) echo "usage: $0 packages RSYM_BINARY | lint" >&2; exit 2 ;;
esac

echo "test_dockerfile_checks $1: $((checks - failures)) passed, $failures failed"
[ $failures -eq 0 ]
