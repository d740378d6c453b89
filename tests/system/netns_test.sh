#!/usr/bin/env bash
# A swarm across three hosts: network namespaces A, B and C, each joined by a veth pair to a
# Linux bridge that lives in a fourth namespace, so nothing touches this machine's own network.
# A runs the world and the beacon (and the Discovery Server), B robots 0-4, C robots 5-9, all
# with the UDP-only profile. Against the embedded run of the same seed it shows the same JSON
# (hash included) with (a) multicast discovery; with multicast off, that the world names every
# missing robot (so the test can fail); (b) a Discovery Server chosen by flag, then by
# ROS_DISCOVERY_SERVER alone; (c) 10% loss and 20 ms delay on C's link (docs/multi-host.md).
#
# Usage: netns_test.sh --bin DIR [--scenario FILE] [--domain D] [--seed S] [--max-time T]
# Needs root and `ip netns`; otherwise it says why and exits 77 (ctest's SKIP_RETURN_CODE).
set -uo pipefail

SKIP=77
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin=""
scenario="$here/../../config/paper.yaml"
domain=180
seed=3
max_time=20
while (($#)); do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --scenario) scenario=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --max-time) max_time=$2; shift 2 ;;
    *) echo "netns_test: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$bin" ] || { echo "netns_test: --bin DIR is required" >&2; exit 2; }

if [ "$(id -u)" -ne 0 ]; then
  echo "netns_test: SKIPPED: needs root to create network namespaces (run ctest as root)"
  exit $SKIP
fi
if ! command -v ip >/dev/null || ! command -v tc >/dev/null; then
  echo "netns_test: SKIPPED: 'ip' or 'tc' not found (Debian package iproute2)"
  exit $SKIP
fi
tag="lsw$$"
if ! ip netns add "${tag}probe" 2>/dev/null; then
  echo "netns_test: SKIPPED: 'ip netns add' failed (no network namespace support here)"
  exit $SKIP
fi
ip netns del "${tag}probe"

t0=$EPOCHREALTIME
since() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'; }
elapsed() { printf '%6s s' "$(since "$t0")"; }
say() { echo "[$(elapsed)] $*"; }

work=$(mktemp -d /tmp/levyswarm-netns.XXXXXX)
ns_br="${tag}br"
hosts=(a b c)
declare -A addr=([a]=10.231.0.1 [b]=10.231.0.2 [c]=10.231.0.3)
pids=()    # the swarm's processes, stopped by pid whatever happens
server=""  # the Discovery Server's pid
declare -A role_of
shm_list() { ls /dev/shm 2>/dev/null | grep -E 'fastrtps|fast_datasharing' | sort; }
shm_list >"$work/shm.before"
status=1

stop_pids() {
  local pid
  for pid in "$@"; do kill -TERM "$pid" 2>/dev/null; done
  for _ in $(seq 50); do
    local alive=0
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  for pid in "$@"; do kill -KILL "$pid" 2>/dev/null; done
  for pid in "$@"; do wait "$pid" 2>/dev/null; done
}

cleanup() {
  ((${#pids[@]})) && stop_pids "${pids[@]}"
  [ -n "$server" ] && stop_pids "$server"
  local ns
  for ns in "${tag}a" "${tag}b" "${tag}c" "$ns_br"; do ip netns del "$ns" 2>/dev/null; done
  local left
  left=$(ip netns list | grep -c "^$tag" || true)
  ((left == 0)) || { echo "netns_test: FAIL: namespaces left behind"; status=1; }
  # Our processes map no segment (checked in every run); new ones here are someone else's,
  # so they are named, not failed.
  shm_list >"$work/shm.after"
  local new
  new=$(comm -13 "$work/shm.before" "$work/shm.after" | head -5)
  [ -z "$new" ] || echo "netns_test: note: new segments in /dev/shm, not ours:" $new
  if ((status == 0)); then rm -rf "$work"; else echo "netns_test: logs kept in $work"; fi
  echo "netns_test: $( ((status == 0)) && echo PASS || echo FAIL ) in $(elapsed)"
  exit $status
}
trap cleanup EXIT
trap 'echo "netns_test: interrupted"; exit 1' INT TERM

fail() { echo "netns_test: FAIL: $*"; exit 1; }

# The three hosts and the bridge joining them.
ip netns add "$ns_br" || fail "cannot create namespace $ns_br"
# No IGMP snooping: the bridge floods multicast like a plain switch (mcast_flood per port).
ip -n "$ns_br" link add br0 type bridge mcast_snooping 0
ip -n "$ns_br" link set br0 up
ip -n "$ns_br" link set lo up
for h in "${hosts[@]}"; do
  ns="${tag}$h"
  ip netns add "$ns" || fail "cannot create namespace $ns"
  ip link add "${tag}$h" netns "$ns" type veth peer name "port_$h" netns "$ns_br" ||
    fail "cannot create a veth pair"
  ip -n "$ns" link set "${tag}$h" name eth0
  ip -n "$ns" addr add "${addr[$h]}/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set lo up
  ip -n "$ns_br" link set "port_$h" master br0
  ip -n "$ns_br" link set "port_$h" up
done
say "hosts A ${addr[a]}, B ${addr[b]}, C ${addr[c]} on a bridge (namespaces $tag*)"

multicast() {  # on|off on every host, and the bridge forwards multicast or not
  for h in "${hosts[@]}"; do
    ip -n "$ns_br" link set "port_$h" type bridge_slave mcast_flood "$1"
    ip -n "${tag}$h" link set eth0 multicast "$1"
    if [ "$1" = on ]; then
      ip -n "${tag}$h" route replace 224.0.0.0/4 dev eth0
    else
      ip -n "${tag}$h" route del 224.0.0.0/4 dev eth0 2>/dev/null || true
    fi
  done
}

bytes() {  # bytes host h sent and received so far
  ip -n "${tag}$1" -s link show eth0 | awk '/RX:/{getline; rx=$1} /TX:/{getline; tx=$1} END{print tx+rx}'
}

overrides=(--seed "$seed" --max-time "$max_time")
"$bin/levyswarm" run "$scenario" --embedded -q "${overrides[@]}" >"$work/embedded.json" ||
  fail "the embedded run failed"
say "embedded reference: $(cat "$work/embedded.json")"

# file [reference]: the JSON equals the embedded one (or the reference) but for mode and
# wall_time_s, and has no "controller" (the swarm's counters come from agents that levyswarm run
# started; these were started by hand).
same_result() {
  /usr/bin/python3 - "${2:-$work/embedded.json}" "$1" <<'EOF'
import json, sys
def load(path):
    lines = [l for l in open(path) if l.startswith("{")]
    if len(lines) != 1:
        sys.exit(f"expected one JSON line in {path}, got {len(lines)}")
    r = json.loads(lines[0])
    return {k: v for k, v in r.items() if k not in ("mode", "wall_time_s")}
a, b = load(sys.argv[1]), load(sys.argv[2])
if "controller" in b:
    sys.exit("a world whose agents were started by hand reports controller counters")
a.pop("controller", None)
if a != b:
    diff = {k: (a.get(k), b.get(k)) for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)}
    sys.exit(f"differs from the embedded run: {diff}")
EOF
}

# One run across the three hosts. $1 name, $2 domain, $3 world's discovery timeout; the rest are
# extra arguments for every process. Leaves the world's exit code in world_rc.
swarm() {
  local name=$1 d=$2 timeout=$3
  shift 3
  local common=("$scenario" "${overrides[@]}" --domain "$d" --dds-participant-profile levyswarm_udp "$@")
  local run_pids=() before_a before_c i
  before_a=$(bytes a)
  before_c=$(bytes c)
  ip netns exec "${tag}a" "$bin/levyswarm-world" "${common[@]}" --discovery-timeout "$timeout" \
    >"$work/$name.json" 2>"$work/$name.world.log" &
  local world=$!
  pids+=("$world")
  ip netns exec "${tag}a" "$bin/levyswarm-beacon" "${common[@]}" -q 2>"$work/$name.beacon.log" &
  run_pids+=($!)
  role_of[$!]=beacon
  for i in $(seq 0 9); do
    local h=b
    ((i >= 5)) && h=c
    ip netns exec "${tag}$h" "$bin/levyswarm-agent" "${common[@]}" --id "$i" -q \
      2>"$work/$name.agent$i.log" &
    run_pids+=($!)
    role_of[$!]=agent$i
  done
  pids+=("${run_pids[@]}")
  local start=$EPOCHREALTIME
  # UDP only: no process of ours may map a shared-memory segment (which would also bypass the
  # network between namespaces, since they share /dev/shm).
  sleep 2
  local p mapped
  for p in "$world" "${run_pids[@]}"; do
    mapped=$(grep -o '/dev/shm/[^ ]*' "/proc/$p/maps" 2>/dev/null | sort -u | head -3)
    [ -z "$mapped" ] || fail "$name: pid $p maps shared memory: $mapped"
  done
  wait "$world"
  world_rc=$?
  world_wall=$(since "$start")
  # The others exit when the world says "finished"; after a failed world, stop them.
  if ((world_rc != 0)); then
    stop_pids "${run_pids[@]}"
  else
    # As the launcher does: whoever has not exited some seconds after the world gets SIGTERM.
    # Without loss nobody may need it; with loss, the world's last "finished" may be lost
    # after it exited, so a straggler is reported, not failed.
    for _ in $(seq 100); do
      local alive=0 p
      for p in "${run_pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
      ((alive)) || break
      sleep 0.1
    done
    stragglers=()
    for p in "${run_pids[@]}"; do
      if kill -0 "$p" 2>/dev/null; then
        stragglers+=("${role_of[$p]}")
        stop_pids "$p"
      else
        wait "$p" || fail "$name: ${role_of[$p]} exited with an error: $(tail -n 3 "$work/$name.${role_of[$p]}.log")"
      fi
    done
    if ((${#stragglers[@]})); then
      [ "$name" = lossy ] || fail "$name: did not exit after the world: ${stragglers[*]}"
      say "$name: did not exit within 10 s of the world, stopped by SIGTERM: ${stragglers[*]}"
    fi
  fi
  pids=()
  traffic_a=$(($(bytes a) - before_a))
  traffic_c=$(($(bytes c) - before_c))
}

expect_same() {  # name [reference]: the run succeeded and gave the embedded result
  ((world_rc == 0)) || fail "$1: the world exited with $world_rc: $(tail -n 5 "$work/$1.world.log")"
  local why
  why=$(same_result "$work/$1.json" "${2:-}" 2>&1) || fail "$1: $why"
  ((traffic_c > 100000)) || fail "$1: only $traffic_c bytes crossed host C's link"
  say "$1: same JSON as embedded, hash $(grep -o '"hash":"[0-9a-f]*"' "$work/$1.json");" \
    "wall $world_wall s; A's link $((traffic_a / 1024)) KiB, C's $((traffic_c / 1024)) KiB"
}

# (a) Multicast discovery: the same JSON. (Until 2026-12-14 a robot's endpoints stayed unmatched
# here in some attempts: the world created its endpoints with their listener already set, so a
# robot matched before the listener's maps were filled was never counted; docs/multi-host.md.)
multicast on
swarm multicast "$domain" 30
((world_rc == 0)) || fail "multicast: the world exited with $world_rc: $(tail -n 5 "$work/multicast.world.log")"
expect_same multicast

# Multicast off: multicast discovery must now fail, and the world must name who is missing.
multicast off
swarm no_multicast $((domain + 3)) 8
((world_rc != 0)) || fail "no_multicast: the world found its robots without multicast or a server"
grep -q "robots 0, 1, 2, 3, 4, 5, 6, 7, 8, 9" "$work/no_multicast.world.log" ||
  fail "no_multicast: the missing robots are not named: $(cat "$work/no_multicast.world.log")"
say "no_multicast: discovery failed as it must: $(grep -o 'missing: .*' "$work/no_multicast.world.log")"

# (b) A Discovery Server (our subcommand) on host A, multicast still off.
start_server() {  # domain
  ip netns exec "${tag}a" "$bin/levyswarm" discovery-server --listen "0.0.0.0:$((11811 + $1))" \
    --domain "$1" --dds-participant-profile levyswarm_udp -v 2>"$work/server$1.log" &
  server=$!
  sleep 0.5
  kill -0 "$server" 2>/dev/null || fail "the discovery server did not start: $(cat "$work/server$1.log")"
}
stop_server() {  # by SIGINT, as an operator would; it must exit cleanly
  kill -INT "$server"
  wait "$server"
  local rc=$?
  server=""
  ((rc == 0)) || fail "the discovery server exited with $rc on SIGINT"
}
d=$((domain + 4))
start_server "$d"
swarm server_flag "$d" 60 --discovery-server "${addr[a]}:$((11811 + d))"
expect_same server_flag
say "server_flag: the server saw $(grep -c ' joined' "$work/server$d.log") participants join"
stop_server

# (b') The same server chosen by ROS_DISCOVERY_SERVER alone, with no flag.
d=$((domain + 5))
start_server "$d"
export ROS_DISCOVERY_SERVER="${addr[a]}:$((11811 + d))"
swarm server_env "$d" 60
unset ROS_DISCOVERY_SERVER
expect_same server_env
say "server_env: the server saw $(grep -c ' joined' "$work/server$d.log") participants join"
stop_server

# (c) 10% loss and 20 +/- 5 ms delay on host C's link, both ways, with the Discovery Server.
# tc netem where the kernel has it; a kernel without netem (this machine's) gets both from
# levyswarm-link-emulator (tests/support/link_emulator): iptables-legacy's NFQUEUE hands every
# UDP packet C sends (queue 1) and receives (queue 2) to an emulator that holds it for the drawn
# delay. Only without either does the test fall back to nftables' loss, with no delay, and say so.
emulators=()  # the link emulators' pids, stopped with their counts at the end
emulate_c() {  # emulate_c NAME QUEUE: an emulator in C, returned once it has bound its queue
  ip netns exec "${tag}c" "$bin/levyswarm-link-emulator" --queue "$2" --seed "$2" \
    --link "delay=20,jitter=5,dist=uniform,loss=0.1" >"$work/emulator_$1.json" 2>"$work/emulator_$1.err" &
  emulators+=($!)
  pids+=($!)
  for _ in $(seq 100); do
    grep -q "ready" "$work/emulator_$1.err" 2>/dev/null && return 0
    sleep 0.05
  done
  fail "link emulator $1 never bound its queue: $(cat "$work/emulator_$1.err")"
}
impair_c() {
  if ip netns exec "${tag}c" tc qdisc add dev eth0 root netem loss 10% delay 20ms 5ms 2>/dev/null; then
    ip netns exec "$ns_br" tc qdisc add dev port_c root netem loss 10% delay 20ms 5ms ||
      fail "tc netem on the bridge's side failed"
    impaired="tc netem: 10% loss and 20 +/- 5 ms delay, both ways"
  elif [ -x "$bin/levyswarm-link-emulator" ] && command -v iptables-legacy >/dev/null &&
       ip netns exec "${tag}c" iptables-legacy -L -n >/dev/null 2>&1; then
    # --queue-bypass: were an emulator missing, its packets would pass undelayed (and the step
    # time check below would fail the test).
    ip netns exec "${tag}c" iptables-legacy -A OUTPUT -o eth0 -p udp -j NFQUEUE --queue-num 1 --queue-bypass &&
      ip netns exec "${tag}c" iptables-legacy -A INPUT -i eth0 -p udp -j NFQUEUE --queue-num 2 --queue-bypass ||
      fail "iptables-legacy NFQUEUE rules in C failed"
    emulate_c out 1
    emulate_c in 2
    impaired="levyswarm-link-emulator: 10% loss and 20 +/- 5 ms (uniform) delay, both ways"
  elif command -v nft >/dev/null; then
    ip netns exec "${tag}c" nft -f - <<'NFT' || fail "nftables failed"
table inet impair {
  chain in { type filter hook input priority 0; numgen random mod 100 < 10 counter drop; }
  chain out { type filter hook output priority 0; numgen random mod 100 < 10 counter drop; }
}
NFT
    impaired="nftables: 10% loss both ways; NO delay (no sch_netem, no link emulator)"
  else
    fail "neither tc netem (kernel sch_netem), levyswarm-link-emulator with iptables-legacy, nor nft is available"
  fi
  say "impairing host C's link with $impaired"
}
impair_counters() {
  if [[ $impaired == tc* ]]; then
    ip netns exec "${tag}c" tc -s qdisc show dev eth0 | grep -o 'Sent.*dropped [0-9]*'
    ip netns exec "$ns_br" tc -s qdisc show dev port_c | grep -o 'Sent.*dropped [0-9]*'
  elif [[ $impaired == levyswarm-link-emulator* ]]; then
    stop_pids "${emulators[@]}"  # each writes its counts as it stops
    cat "$work/emulator_out.json" "$work/emulator_in.json"
  else
    ip netns exec "${tag}c" nft list table inet impair | grep -o 'chain [a-z]*\|packets [0-9]*' | paste -sd' '
  fi
}
ms_per_step() { grep -o '[0-9.]* ms per step' "$work/$1.world.log" | head -1 | grep -o '^[0-9.]*'; }
impair_c
d=$((domain + 6))
start_server "$d"
swarm lossy "$d" 60 --discovery-server "${addr[a]}:$((11811 + d))"
expect_same lossy
# Sensors and commands travel best effort: the lockstep itself must have made up for the loss.
resends=$(grep -o '[0-9]* resends' "$work/lossy.world.log" | grep -o '^[0-9]*')
[[ -n $resends && $resends -gt 0 ]] || fail "lossy: the world resent no sensors frame under 10% loss"
say "lossy: the world sent $resends sensors frames again"
# The delay must have crossed the link: every step waits for C's five robots, a frame in and a
# command out, each held 15-25 ms (>= 30 ms a step; at the median about 45).
if [[ $impaired != nftables* ]]; then
  bare=$(ms_per_step server_env) slow=$(ms_per_step lossy)
  [[ -n $bare && -n $slow ]] || fail "lossy: no timing line in the world's log"
  /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) >= 30 else 1)" "$slow" ||
    fail "lossy: $slow ms per step under a 20 +/- 5 ms delay each way (without it: $bare): the swarm's traffic did not cross C's emulated link"
  say "lossy: $slow ms per step through the delayed link, $bare without it"
fi
stop_server

# (d) The same link with an actuation delay of 3 control steps (lockstep.actuation_delay_steps):
# the world keeps 4 steps in flight, a lost frame is sent again while later ones are out, and a
# brain answers its frames in step order: the embedded JSON of d = 3, hash included.
delayed=(--set lockstep.actuation_delay_steps=3)
"$bin/levyswarm" run "$scenario" --embedded -q "${overrides[@]}" "${delayed[@]}" >"$work/embedded_d3.json" ||
  fail "the embedded run with d = 3 failed"
d=$((domain + 1))  # unused by the runs above (the namespaces keep it off the host anyway)
start_server "$d"
swarm lossy_d3 "$d" 60 --discovery-server "${addr[a]}:$((11811 + d))" "${delayed[@]}"
expect_same lossy_d3 "$work/embedded_d3.json"
fast=$(ms_per_step lossy_d3)
say "lossy_d3: $fast ms per step with 4 steps in flight, $slow with one;" \
  "$(grep -o '[0-9]* resends, answers in [0-9.]* ms' "$work/lossy_d3.world.log")"
stop_server
say "lossy: on C's link: $(impair_counters | paste -sd';')"

status=0
