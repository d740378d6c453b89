# The swarm as containers found through a Discovery Server, for networks without multicast
# (Docker Swarm overlays, clouds): UDP only, no shared memory, a discovery-server service.
#   docker-compose -f deploy/docker-compose.discovery.yml up --build --scale agent=10
# --scale agent=N must equal the scenario's robots (paper.yaml: 10; or LEVYSWARM_ARGS="--robots N").
version: "3.8"

x-levyswarm: &levyswarm
  image: levyswarm:latest
  environment:
    LEVYSWARM_ARGS: ${LEVYSWARM_ARGS:-}
    LEVYSWARM_DOMAIN: ${LEVYSWARM_DOMAIN:-0}
    LEVYSWARM_PROFILE: levyswarm_udp
    LEVYSWARM_DISCOVERY_SERVER: discovery:11811
  networks: [swarm]
  depends_on: [discovery]

services:
  discovery:
    image: levyswarm:latest
    build:
      context: ..
      dockerfile: deploy/docker/Dockerfile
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
  beacon:
    <<: *levyswarm
    command: ["beacon"]
  agent:
    <<: *levyswarm
    command: ["agent", "-q"]

networks:
  swarm:
    driver: bridge
