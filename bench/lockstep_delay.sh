#!/usr/bin/env bash
# ms per step against one-way delay, jitter and lockstep.actuation_delay_steps d, on three
# namespace hosts: A (world, beacon) and B, C (half the robots each, one process per robot),
# joined by a bridge; levyswarm-link-emulator (NFQUEUE, both ways) on B's and C's links, so a
# frame from the world to any robot and its answer each cross one emulated link. Every run is
# checked against the embedded run of the same d (hash), and the link is measured from outside
# the emulator while the swarm runs: a UDP echo (tests/system/udp_echo.py) from B to A, whose
# round trip crosses B's emulated link both ways.
#
# Usage: bench/lockstep_delay.sh [--bin DIR] [--robots N] [--max-time S] [--seed S]
#          [--delays "0 2 10 20 50"] [--jitters "0 5"] [--ds "0 1 2 4"] [--out FILE]
# Needs root, ip netns and iptables-legacy. Prints one TSV line per run and, at the end, a
# Markdown table (also written to --out). Quiet machine: nothing else running.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin="$here/../build/bin"
robots=10
max_time=10
seed=3
delays="0 2 10 20 50"
jitters="0 5"
ds="0 1 2 4"
out=""
while (($#)); do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --robots) robots=$2; shift 2 ;;
    --max-time) max_time=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --delays) delays=$2; shift 2 ;;
    --jitters) jitters=$2; shift 2 ;;
    --ds) ds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "lockstep_delay: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "lockstep_delay: needs root (network namespaces)" >&2; exit 2; }
command -v iptables-legacy >/dev/null || { echo "lockstep_delay: needs iptables-legacy" >&2; exit 2; }
[ -x "$bin/levyswarm-link-emulator" ] || { echo "lockstep_delay: no $bin/levyswarm-link-emulator" >&2; exit 2; }
scenario="$here/../config/paper.yaml"
tag="lsb$$"
work=$(mktemp -d /tmp/levyswarm-delay-bench.XXXXXX)
pids=()
stop_all() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  pids=()
}
echo_server=""
cleanup() {
  stop_all
  [ -n "$echo_server" ] && kill "$echo_server" 2>/dev/null
  local ns
  for ns in "${tag}a" "${tag}b" "${tag}c" "${tag}br"; do ip netns del "$ns" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

declare -A addr=([a]=10.232.0.1 [b]=10.232.0.2 [c]=10.232.0.3)
ip netns add "${tag}br"
ip -n "${tag}br" link add br0 type bridge mcast_snooping 0
ip -n "${tag}br" link set br0 up
for h in a b c; do
  ip netns add "${tag}$h"
  ip link add "${tag}$h" netns "${tag}$h" type veth peer name "port_$h" netns "${tag}br"
  ip -n "${tag}$h" link set "${tag}$h" name eth0
  ip -n "${tag}$h" addr add "${addr[$h]}/24" dev eth0
  ip -n "${tag}$h" link set eth0 up
  ip -n "${tag}$h" link set lo up
  ip -n "${tag}$h" route add 224.0.0.0/4 dev eth0
  ip -n "${tag}br" link set "port_$h" master br0
  ip -n "${tag}br" link set "port_$h" up
done

emulators=()
impair() {  # delay_ms jitter_ms: both ways on B's and C's links; nothing for 0/0
  local spec="delay=$1"
  (($2 > 0)) && spec+=",jitter=$2,dist=uniform"
  [ "$1" = 0 ] && [ "$2" = 0 ] && return 0
  local h q=1
  for h in b c; do
    ip netns exec "${tag}$h" iptables-legacy -A OUTPUT -o eth0 -p udp -j NFQUEUE --queue-num $q --queue-bypass
    ip netns exec "${tag}$h" "$bin/levyswarm-link-emulator" --queue $q --seed $q --link "$spec" \
      >/dev/null 2>"$work/em$q.err" &
    emulators+=($!)
    q=$((q + 1))
    ip netns exec "${tag}$h" iptables-legacy -A INPUT -i eth0 -p udp -j NFQUEUE --queue-num $q --queue-bypass
    ip netns exec "${tag}$h" "$bin/levyswarm-link-emulator" --queue $q --seed $q --link "$spec" \
      >/dev/null 2>"$work/em$q.err" &
    emulators+=($!)
    q=$((q + 1))
  done
  sleep 0.5
}
unimpair() {
  local p h
  for p in "${emulators[@]}"; do kill -TERM "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  emulators=()
  for h in b c; do
    ip netns exec "${tag}$h" iptables-legacy -F OUTPUT
    ip netns exec "${tag}$h" iptables-legacy -F INPUT
  done
}

echo_py="$here/../tests/system/udp_echo.py"
ip netns exec "${tag}a" /usr/bin/python3 "$echo_py" serve 9999 &
echo_server=$!
rows=()
printf 'delay_ms\tjitter_ms\td\tping_rtt_ms\tms_per_step\tmedian\tp99\treal_time_x\tresends\tsame_as_embedded\n'
domain=30
for delay in $delays; do
  for jitter in $jitters; do
    { [ "$delay" = 0 ] && [ "$jitter" != 0 ]; } && continue
    impair "$delay" "$jitter"
    for d in $ds; do
      domain=$((domain + 1))
      common=("$scenario" --seed "$seed" --max-time "$max_time" --robots "$robots" --domain "$domain"
              --dds-participant-profile levyswarm_udp --set "lockstep.actuation_delay_steps=$d")
      want=$("$bin/levyswarm" run "${common[@]}" --embedded -q | grep -o '"hash":"[0-9a-f]*"')
      ip netns exec "${tag}a" "$bin/levyswarm-world" "${common[@]}" >"$work/world.json" 2>"$work/world.log" &
      world=$!
      ip netns exec "${tag}a" "$bin/levyswarm-beacon" "${common[@]}" -q 2>/dev/null &
      pids+=($!)
      for ((i = 0; i < robots; i++)); do
        h=b
        ((i >= robots / 2)) && h=c
        ip netns exec "${tag}$h" "$bin/levyswarm-agent" "${common[@]}" --id "$i" -q 2>/dev/null &
        pids+=($!)
      done
      ping=$(ip netns exec "${tag}b" /usr/bin/python3 "$echo_py" probe "${addr[a]}" 9999 20 100 2>/dev/null |
             /usr/bin/python3 -c 'import json, sys; r = json.loads(sys.stdin.read())["rtt_ms"]; print("%.1f (%.1f)" % (r["median"], r["p99"]))' 2>/dev/null)
      wait "$world"
      rc=$?
      stop_all
      t=$(grep -o 'timing: .*' "$work/world.log")
      per=$(grep -o '[0-9.]* ms per step' <<<"$t" | grep -o '^[0-9.]*')
      med=$(grep -o 'median [0-9.]*' <<<"$t" | head -1 | grep -o '[0-9.]*$')
      p99=$(grep -o 'p99 [0-9.]*' <<<"$t" | grep -o '[0-9.]*$')
      res=$(grep -o '[0-9]* resends' <<<"$t" | grep -o '^[0-9]*')
      got=$(grep -o '"hash":"[0-9a-f]*"' "$work/world.json")
      same=no
      ((rc == 0)) && [ -n "$got" ] && [ "$got" = "$want" ] && same=yes
      rt=$(awk -v p="${per:-0}" 'BEGIN { if (p > 0) printf "%.2f", 32 / p; else print "-" }')  # paper.yaml: dt 32 ms
      row=$(printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s' "$delay" "$jitter" "$d" "${ping:--}" "${per:--}" \
            "${med:--}" "${p99:--}" "$rt" "${res:--}" "$same")
      echo "$row"
      rows+=("$row")
    done
    unimpair
  done
done

table="| one-way delay (B, C links) | jitter | d | UDP echo B-A, median (p99) ms | ms per step | median | p99 | real-time factor | resends | = embedded |
|---|---|---|---|---|---|---|---|---|---|"
for row in "${rows[@]}"; do
  IFS=$'\t' read -r a b c e f g h i j k <<<"$row"
  table+=$'\n'"| $a ms | +/- $b ms | $c | $e | $f | $g | $h | ${i}x | $j | $k |"
done
echo
echo "$table"
[ -z "$out" ] || printf '%s\n' "$table" >"$out"
