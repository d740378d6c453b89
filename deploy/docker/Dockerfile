# levyswarm in a container: Debian 12, Debian's own packages only (Fast DDS 2.9, Bullet,
# yaml-cpp ...), a build stage and a small runtime stage with the four executables, the
# scenarios and the DDS profiles. Build from the repository root:
#   docker build -f deploy/docker/Dockerfile -t levyswarm .
FROM debian:12 AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      cmake g++ ninja-build pkg-config \
      libfastrtps-dev libfastcdr-dev fastddsgen \
      libeigen3-dev libbullet-dev libyaml-cpp-dev \
      libgtest-dev libcli11-dev libspdlog-dev nlohmann-json3-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
 && cmake --build /build --target levyswarm levyswarm-world levyswarm-beacon levyswarm-agent

FROM debian:12-slim
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libfoonathan-memory0.7.2 libtinyxml2-9 libssl3 \
      libbullet3.24 libyaml-cpp0.7 libsqlite3-0 \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /build/bin/levyswarm /build/bin/levyswarm-world /build/bin/levyswarm-beacon \
                  /build/bin/levyswarm-agent /usr/local/bin/
COPY config/ /opt/levyswarm/config/
COPY deploy/docker/entrypoint.sh /usr/local/bin/levyswarm-entrypoint
# Containers have no shared memory between them: UDP only (config/dds_profiles.xml).
ENV LEVYSWARM_DDS_PROFILES=/opt/levyswarm/config/dds_profiles.xml \
    LEVYSWARM_SCENARIO=/opt/levyswarm/config/paper.yaml
WORKDIR /opt/levyswarm
ENTRYPOINT ["/usr/local/bin/levyswarm-entrypoint"]
CMD ["world"]
