#!/bin/sh
# Container entrypoint: `world`, `beacon`, `agent` or `discovery-server`, then extra flags.
# Everyone gets the scenario, the run's overrides, the domain and discovery from the environment:
#   LEVYSWARM_SCENARIO   scenario file (default: the image's config/paper.yaml)
#   LEVYSWARM_ARGS       overrides for every process, e.g. "--seed 3 --max-time 60"
#   LEVYSWARM_WORLD_ARGS the world's own flags, e.g. "--pace 1 --step-deadline 1"
#   LEVYSWARM_DOMAIN     DDS domain id (default 0)
#   LEVYSWARM_PROFILE    participant profile (default levyswarm_udp: no SHM between containers)
#   LEVYSWARM_DISCOVERY_SERVER  HOST:PORT of a Discovery Server, a name allowed (unset:
#                        ROS_DISCOVERY_SERVER if set, which wants an IP, else multicast)
# An agent's robot ids: LEVYSWARM_ROBOT_IDS ("3", "0-4"), else the replica number that compose
# puts at the end of the container's name (project_agent_1 -> robot 0), read from Docker's DNS.
set -eu
role=${1:-world}
[ $# -gt 0 ] && shift
scenario=${LEVYSWARM_SCENARIO:-/opt/levyswarm/config/paper.yaml}
domain=${LEVYSWARM_DOMAIN:-0}
profile=${LEVYSWARM_PROFILE:-levyswarm_udp}
bus="--domain $domain --dds-participant-profile $profile"
[ -n "${LEVYSWARM_DISCOVERY_SERVER:-}" ] && [ "$role" != discovery-server ] &&
  bus="$bus --discovery-server $LEVYSWARM_DISCOVERY_SERVER"
# shellcheck disable=SC2086 # LEVYSWARM_ARGS is a list of flags
case "$role" in
  world) exec levyswarm-world "$scenario" ${LEVYSWARM_ARGS:-} ${LEVYSWARM_WORLD_ARGS:-} $bus "$@" ;;
  beacon) exec levyswarm-beacon "$scenario" ${LEVYSWARM_ARGS:-} $bus "$@" ;;
  agent)
    ids=${LEVYSWARM_ROBOT_IDS:-}
    if [ -z "$ids" ]; then
      # The container's own name, from Docker's DNS (not /etc/hosts, which holds the container
      # id): project_agent_N (compose v1) or project-agent-N (v2). N starts at 1, ids at 0.
      name=$(getent -s dns hosts "$(hostname -i | cut -d' ' -f1)" | awk '{print $2}' | cut -d. -f1)
      n=${name##*[_-]}
      case "$n" in
        ''|*[!0-9]*) echo "levyswarm-entrypoint: cannot tell the replica number from '$name';" \
                          "set LEVYSWARM_ROBOT_IDS" >&2; exit 1 ;;
      esac
      ids=$((n - 1))
    fi
    exec levyswarm-agent "$scenario" --ids "$ids" ${LEVYSWARM_ARGS:-} $bus "$@" ;;
  discovery-server)
    exec levyswarm discovery-server --listen "0.0.0.0:${LEVYSWARM_DISCOVERY_PORT:-11811}" \
      $bus "$@" ;;
  *) exec "$role" "$@" ;;
esac
