#!/usr/bin/env bash
# The compose files are valid: `docker-compose config` parses and resolves them (no Docker
# engine needed), and each defines the services a swarm needs, scalable agents, UDP only, an
# explicit subnet. tests/system/docker_rig_test.py runs them on an engine.
# Usage: compose_test.sh DEPLOY_DIR. Without docker-compose (Debian package docker-compose,
# installed by deploy/scripts/setup.sh) it says why and exits 77 (ctest's SKIP_RETURN_CODE).
set -euo pipefail
deploy=${1:?usage: compose_test.sh DEPLOY_DIR}
if ! command -v docker-compose >/dev/null; then
  echo "compose_test: SKIPPED: docker-compose not found (apt-get install docker-compose)"
  exit 77
fi
fail() { echo "compose_test: FAIL: $*"; exit 1; }
check_file() {  # file, services it must have
  local file=$1
  shift
  local out
  out=$(cd "$deploy" && docker-compose -f "$file" config 2>&1) || fail "$file: $out"
  local services
  services=$(cd "$deploy" && docker-compose -f "$file" config --services | sort | paste -sd' ')
  for s in "$@"; do
    [[ " $services " == *" $s "* ]] || fail "$file: no service '$s' (has: $services)"
  done
  # A scaled service must not pin a container name, and no container may use shared memory.
  grep -q "container_name" <<<"$out" && fail "$file: container_name set (breaks --scale agent=N)"
  grep -q "LEVYSWARM_PROFILE: levyswarm_udp" <<<"$out" || fail "$file: not on the UDP-only profile"
  grep -q "ipc: host" <<<"$out" && fail "$file: ipc: host would share /dev/shm between containers"
  # An explicit subnet (a container rejoins with its own address), moved by LEVYSWARM_SUBNET.
  grep -q "subnet: 10\.218\." <<<"$out" || fail "$file: no explicit subnet in 10.218.x"
  local moved
  moved=$(cd "$deploy" && LEVYSWARM_SUBNET=10.99.7.0/24 docker-compose -f "$file" config)
  grep -q "subnet: 10.99.7.0/24" <<<"$moved" || fail "$file: LEVYSWARM_SUBNET does not set the subnet"
  echo "compose_test: $file: valid; services: $services"
}
check_file docker-compose.yml world beacon agent
check_file docker-compose.discovery.yml discovery world beacon agent
out=$(cd "$deploy" && docker-compose -f docker-compose.discovery.yml config)
grep -q "LEVYSWARM_DISCOVERY_SERVER: discovery:11811" <<<"$out" ||
  fail "docker-compose.discovery.yml: the swarm does not use the discovery service"
sh -n "$deploy/docker/entrypoint.sh" || fail "deploy/docker/entrypoint.sh has a syntax error"
echo "compose_test: PASS"
