# One swarm as containers on one Docker host, found by multicast on the compose bridge network:
#   docker-compose -f deploy/docker-compose.yml up --build --scale agent=10
# --scale agent=N must equal the scenario's robots (paper.yaml: 10; or LEVYSWARM_ARGS="--robots N").
# Each agent takes its robot id from its container's replica number (docs/multi-host.md).
# Set the run with LEVYSWARM_ARGS (e.g. "--seed 3 --max-time 60") and LEVYSWARM_DOMAIN.
version: "3.8"

x-levyswarm: &levyswarm
  image: levyswarm:latest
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
    command: ["world"]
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
