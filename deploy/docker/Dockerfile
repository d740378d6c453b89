# levyswarm in a container: Debian 12, Debian's own packages only (Fast DDS 2.9, Bullet,
# yaml-cpp, libpython3.11 ...), a runtime stage with the four executables, the scenarios and
# the DDS profiles.
# Build from the repository root (compiles from source: 26 min measured on 2 shared cores):
#   docker build -f deploy/docker/Dockerfile -t levyswarm .
# BASE is any Debian 12 image; without a registry, a local one made by debootstrap:
#   debootstrap --variant=minbase bookworm /tmp/rootfs
#   tar -C /tmp/rootfs -c . | docker import - levyswarm-base:bookworm
#   docker build -f deploy/docker/Dockerfile --build-arg BASE=levyswarm-base:bookworm -t levyswarm .
# --target prebuilt takes executables already built on a Debian 12 host instead of compiling:
# from a context that holds bin/levyswarm* (tests/system/docker_rig_test.sh stages one).
#
# The stage order matters: the classic builder (no BuildKit) builds every stage before the
# target, so `prebuilt` comes before `build` and never compiles.
ARG BASE=debian:12

# What the executables link against, and the files every image has.
FROM ${BASE} AS runtime
# On every image and layer from here on: a test finds what its builds left by this label.
LABEL org.levyswarm.image=levyswarm
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libfoonathan-memory0.7.2 libtinyxml2-9 libssl3 \
      libbullet3.24 libyaml-cpp0.7 libsqlite3-0 \
      libpython3.11 \
 && rm -rf /var/lib/apt/lists/*
COPY config/ /opt/levyswarm/config/
COPY deploy/docker/entrypoint.sh /usr/local/bin/levyswarm-entrypoint
# Containers have no shared memory between them: UDP only (config/dds_profiles.xml).
ENV LEVYSWARM_DDS_PROFILES=/opt/levyswarm/config/dds_profiles.xml \
    LEVYSWARM_SCENARIO=/opt/levyswarm/config/paper.yaml
WORKDIR /opt/levyswarm
ENTRYPOINT ["/usr/local/bin/levyswarm-entrypoint"]
CMD ["world"]

# Executables from the context's bin/. From the repository's context (no bin/) the wildcard
# matches nothing and this stage only repeats the entrypoint: the default build passes through
# it cheaply.
FROM runtime AS prebuilt
COPY deploy/docker/entrypoint.sh bin/levyswarm* /usr/local/bin/

FROM ${BASE} AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      cmake g++ ninja-build pkg-config \
      libfastrtps-dev libfastcdr-dev fastddsgen \
      libeigen3-dev libbullet-dev libyaml-cpp-dev libssl-dev \
      libgtest-dev libcli11-dev libspdlog-dev nlohmann-json3-dev \
      libasio-dev libwebsocketpp-dev pybind11-dev python3-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# JOBS: parallel compile jobs (empty: ninja's default, the CPUs plus two).
ARG JOBS=
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DLEVYSWARM_BUILD_TESTS=OFF \
          -DLEVYSWARM_BUILD_BENCH=OFF \
 && cmake --build /build ${JOBS:+-j "$JOBS"} --target levyswarm levyswarm-world levyswarm-beacon levyswarm-agent levyswarm_py_core

# The default target: the executables compiled above.
FROM runtime AS levyswarm
COPY --from=build /build/bin/levyswarm /build/bin/levyswarm-world /build/bin/levyswarm-beacon \
                  /build/bin/levyswarm-agent /usr/local/bin/
# The levyswarm Python package, where the executables look for it (bin/../python): a Python
# brain (--brain python:FILE:CLASS, docs/python.md) needs its levyswarm._brain.
COPY --from=build /build/python /usr/local/python
