# rsym image: a build stage that compiles rsym and runs its test suite (a failing test fails the
# build), and a slim runtime stage with only the shared libraries the rsym binary links.
#   docker build -t rsym .
#   docker run --rm --user "$(id -u):$(id -g)" -v "$PWD:/data" rsym \
#     batch /data/datasets.txt -o /data/results --data-root /data/sets
# docs/DOCKER.md explains both stages; tools/check-dockerfile-packages.py (a CTest test) keeps
# the package lists below in step with .ci/install-deps, CMake's find_package() calls and the
# binary's shared libraries, and tools/lint-dockerfile.sh lints this file.

FROM debian:bookworm AS build
# Exactly `.ci/install-deps --list build`.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build ccache pkg-config \
      libeigen3-dev libspectra-dev libtbb-dev libcgal-dev libhdf5-dev libcli11-dev catch2 libpng-dev zlib1g-dev \
      hdf5-tools python3 python3-h5py python3-numpy \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# Only what the build and the tests read (the manifest tests parse datasets.txt; the
# hash_results and rsym_results tests run the two Python tools): no build trees, results, .git
# or CI files.
COPY CMakeLists.txt datasets.txt ./
COPY kernels/ kernels/
COPY io/ io/
COPY engine/ engine/
COPY tests/ tests/
COPY tools/hash-results.py tools/rsym_results.py tools/
# The tests run as an unprivileged user, as the image does; as root the unreadable-file test
# of the mesh reader would only skip. The benchmarks are not part of the image.
# Labels excluded from CTest: "delivery" checks the CI host (Dockerfile lint, package lists,
# the local Slurm cluster) and needs files and tools deliberately left out of this stage.
RUN useradd --create-home --uid 1000 builder && chown -R builder /src
USER builder
# A compiler cache the builder may lend, read-only (tools/container-check.sh lends the host's):
#   --volume DIR:/ccache:ro --build-arg CCACHE_DIR=/ccache --build-arg CCACHE_READONLY=true
# Without one, ccache starts empty and everything is compiled.
ARG CCACHE_DIR=/home/builder/.cache/ccache
ARG CCACHE_READONLY=false
ENV CCACHE_BASEDIR=/src CCACHE_SLOPPINESS=locale CCACHE_TEMPDIR=/tmp
# The tests the stage runs: "all" (the suite but the delivery checks) or "unit" (the kernels and
# io executables; CI passes it, having run the whole suite on the same packages just before).
ARG RSYM_IMAGE_TESTS=all
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRSYM_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)" \
 && if [ "$RSYM_IMAGE_TESTS" = unit ]; then set -- --label-regex unit; \
    else set -- --label-exclude delivery; fi \
 && ctest --test-dir build --output-on-failure "$@" \
 && strip build/rsym

FROM debian:bookworm-slim AS runtime
# The runtime library package of each shared library build/rsym links (see docs/DOCKER.md),
# plus tini as PID 1 so that Ctrl-C and `docker stop` reach rsym (exit code 130, no partial files).
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libtbb12 libhdf5-103-1 libgmp10 libpng16-16 zlib1g tini \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --create-home --uid 1000 rsym
COPY --from=build /src/build/rsym /usr/local/bin/rsym
# Fails the image build when a runtime library is missing.
RUN /usr/local/bin/rsym --version
USER rsym
WORKDIR /data
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/rsym"]
CMD ["--help"]
