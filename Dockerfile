# rsym image: a build stage that compiles and runs the whole test suite, and a slim runtime
# stage with only the shared libraries rsym links against.
#   docker build -t rsym .
#   docker run --rm -v "$PWD:/data" rsym detect /data/mesh.off -o /data/mesh.h5

FROM debian:bookworm AS build
# Same package list as .ci/install-deps.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build ccache pkg-config \
      libeigen3-dev libspectra-dev libtbb-dev libcgal-dev libhdf5-dev libcli11-dev libpng-dev catch2 \
      hdf5-tools python3 python3-h5py python3-numpy \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
 && cmake --build build -j"$(nproc)" \
 && ctest --test-dir build --output-on-failure

FROM debian:bookworm-slim AS runtime
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libtbb12 libhdf5-103-1 libgmp10 libpng16-16 tini \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --create-home --uid 1000 rsym
COPY --from=build /src/build/rsym /usr/local/bin/rsym
USER rsym
WORKDIR /data
ENTRYPOINT ["/usr/bin/tini", "--", "/usr/local/bin/rsym"]
CMD ["--help"]
