# The swarm as containers found through a Discovery Server, for networks without multicast
# (Docker Swarm overlays, clouds): UDP only, no shared memory, a discovery-server service.
#   docker build -f deploy/docker/Dockerfile -t levyswarm .
#   docker-compose -f deploy/docker-compose.discovery.yml up --scale agent=10 --abort-on-container-exit --exit-code-from world
# --scale agent=N must equal the scenario's robots (paper.yaml: 10; or LEVYSWARM_ARGS="--robots N").
# Environment: as deploy/docker-compose.yml; LEVYSWARM_SUBNET defaults to 10.218.1.0/24 here, so
# that both files can be up at once.
version: "3.8"

x-levyswarm: &levyswarm
  image: ${LEVYSWARM_IMAGE:-levyswarm:latest}
  environment:
    LEVYSWARM_ARGS: ${LEVYSWARM_ARGS:-}
    LEVYSWARM_DOMAIN: ${LEVYSWARM_DOMAIN:-0}
    LEVYSWARM_PROFILE: levyswarm_udp
    LEVYSWARM_DISCOVERY_SERVER: discovery:11811
  networks: [swarm]
  depends_on: [discovery]

services:
  discovery:
    image: ${LEVYSWARM_IMAGE:-levyswarm:latest}
    build:
      context: ..
      dockerfile: deploy/docker/Dockerfile
      args:
        BASE: ${LEVYSWARM_BASE:-debian:12}
    command: ["discovery-server", "-v"]
    environment:
      LEVYSWARM_DOMAIN: ${LEVYSWARM_DOMAIN:-0}
      LEVYSWARM_PROFILE: levyswarm_udp
      LEVYSWARM_DISCOVERY_PORT: "11811"
    networks: [swarm]
    expose: ["11811/udp"]
  world:
    <<: *levyswarm
    command: ["world"]
    environment:
      LEVYSWARM_ARGS: ${LEVYSWARM_ARGS:-}
      LEVYSWARM_WORLD_ARGS: ${LEVYSWARM_WORLD_ARGS:-}
      LEVYSWARM_DOMAIN: ${LEVYSWARM_DOMAIN:-0}
      LEVYSWARM_PROFILE: levyswarm_udp
      LEVYSWARM_DISCOVERY_SERVER: discovery:11811
  beacon:
    <<: *levyswarm
    command: ["beacon"]
  agent:
    <<: *levyswarm
    command: ["agent", "-q"]

networks:
  swarm:
    driver: bridge
    ipam:
      config:
        - subnet: ${LEVYSWARM_SUBNET:-10.218.1.0/24}
