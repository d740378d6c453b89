# One swarm as containers on one Docker host, found by multicast on the compose bridge network:
#   docker build -f deploy/docker/Dockerfile -t levyswarm .
#   docker-compose -f deploy/docker-compose.yml up --scale agent=10 --abort-on-container-exit --exit-code-from world
# --scale agent=N must equal the scenario's robots (paper.yaml: 10; or LEVYSWARM_ARGS="--robots N").
# Each agent takes its robot id from its container's replica number (docs/multi-host.md).
# Environment (all optional):
#   LEVYSWARM_ARGS        the run's overrides for every process, e.g. "--seed 3 --max-time 60"
#   LEVYSWARM_WORLD_ARGS  the world's own flags, e.g. "--pace 1 --step-deadline 1"
#   LEVYSWARM_DOMAIN      DDS domain id (default 0)
#   LEVYSWARM_SUBNET      the network's subnet (default 10.218.0.0/24; change it where it collides)
#   LEVYSWARM_IMAGE       the image (default levyswarm:latest)
#   LEVYSWARM_BASE        the Debian 12 image a `--build` starts from (default debian:12)
version: "3.8"

x-levyswarm: &levyswarm
  image: ${LEVYSWARM_IMAGE:-levyswarm:latest}
  environment:
    LEVYSWARM_ARGS: ${LEVYSWARM_ARGS:-}
    LEVYSWARM_DOMAIN: ${LEVYSWARM_DOMAIN:-0}
    LEVYSWARM_PROFILE: levyswarm_udp   # no shared memory between containers
  networks: [swarm]

services:
  world:
    <<: *levyswarm
    build:
      context: ..
      dockerfile: deploy/docker/Dockerfile
      args:
        BASE: ${LEVYSWARM_BASE:-debian:12}
    command: ["world"]
    environment:
      LEVYSWARM_ARGS: ${LEVYSWARM_ARGS:-}
      LEVYSWARM_WORLD_ARGS: ${LEVYSWARM_WORLD_ARGS:-}
      LEVYSWARM_DOMAIN: ${LEVYSWARM_DOMAIN:-0}
      LEVYSWARM_PROFILE: levyswarm_udp
  beacon:
    <<: *levyswarm
    command: ["beacon"]
    depends_on: [world]
  agent:
    <<: *levyswarm
    command: ["agent", "-q"]
    depends_on: [world]

networks:
  swarm:
    driver: bridge
    # An explicit subnet: fixed addresses let a container rejoin with its own address
    # (docker network connect --ip), and a subnet that collides with the site's can be moved.
    ipam:
      config:
        - subnet: ${LEVYSWARM_SUBNET:-10.218.0.0/24}
