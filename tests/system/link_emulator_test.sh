#!/usr/bin/env bash
# The link emulator (tests/support/link_emulator), checked from outside: two network namespaces
# joined by a veth pair, iptables-legacy's NFQUEUE target handing host C's UDP to one
# levyswarm-link-emulator per direction, and a UDP echo (udp_echo.py) from C to A that measures
# what the link does: the bare link's round trip first, then each impairment against it, with
# the emulators' own counts as proof that the packets went through them.
#
# Usage: link_emulator_test.sh --bin DIR
# Needs root, `ip netns`, iptables-legacy and the nfnetlink_queue kernel module; without them it
# says why and exits 77 (ctest's SKIP_RETURN_CODE).
set -uo pipefail

SKIP=77
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin=""
while (($#)); do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    *) echo "link_emulator_test: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$bin" ] || { echo "link_emulator_test: --bin DIR is required" >&2; exit 2; }
emulator="$bin/levyswarm-link-emulator"
echo_py="$here/udp_echo.py"
skip() { echo "link_emulator_test: SKIPPED: $*"; exit $SKIP; }
[ "$(id -u)" -eq 0 ] || skip "needs root for network namespaces and iptables"
[ -x "$emulator" ] || skip "$emulator not built (Debian package libnetfilter-queue-dev)"
command -v iptables-legacy >/dev/null || skip "iptables-legacy not found (Debian package iptables)"
tag="lem$$"
ip netns add "${tag}a" 2>/dev/null || skip "'ip netns add' failed (no network namespace support here)"
ip netns add "${tag}c"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  ip netns del "${tag}a" 2>/dev/null
  ip netns del "${tag}c" 2>/dev/null
  rm -rf "$work"
}
work=$(mktemp -d /tmp/levyswarm-link.XXXXXX)
trap cleanup EXIT
fail() { echo "FAIL link_emulator: $*"; echo "link_emulator: 0 passed, 1 failed"; exit 1; }
A=10.233.0.1
C=10.233.0.2
ip link add veth_a netns "${tag}a" type veth peer name veth_c netns "${tag}c" || fail "veth pair"
ip -n "${tag}a" addr add $A/24 dev veth_a
ip -n "${tag}c" addr add $C/24 dev veth_c
for ns in a c; do
  ip -n "${tag}$ns" link set lo up
  ip -n "${tag}$ns" link set "veth_$ns" up
done
inc() { ip netns exec "${tag}c" "$@"; }
inc iptables-legacy -L -n >/dev/null 2>&1 || skip "iptables-legacy cannot run in a network namespace here"

ip netns exec "${tag}a" /usr/bin/python3 "$echo_py" serve 9000 &
pids+=($!)
sleep 0.3

# One emulator per direction of C's link: queue 1 what C sends, queue 2 what C receives.
# --queue-bypass: without an emulator bound the packets pass, so a missing one shows as no delay.
inc iptables-legacy -A OUTPUT -o veth_c -p udp -j NFQUEUE --queue-num 1 --queue-bypass || fail "iptables OUTPUT"
inc iptables-legacy -A INPUT -i veth_c -p udp -j NFQUEUE --queue-num 2 --queue-bypass || fail "iptables INPUT"
emulate() {  # emulate NAME QUEUE LINK: starts an emulator in C, returns once it is bound
  # Not through a function: $! must be the emulator itself (ip netns exec execs it).
  ip netns exec "${tag}c" "$emulator" --queue "$2" --link "$3" --seed 7 >"$work/$1.json" 2>"$work/$1.err" &
  pids+=($!)
  for _ in $(seq 100); do
    grep -q "ready" "$work/$1.err" 2>/dev/null && return 0
    sleep 0.05
  done
  fail "emulator $1 never bound its queue: $(cat "$work/$1.err")"
}
stop_emulators() {  # their counts, written as they stop, land in $work/NAME.json
  for p in "${pids[@]:1}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]:1}"; do wait "$p" 2>/dev/null; done
  pids=("${pids[0]}")
}
probe() { inc /usr/bin/python3 "$echo_py" probe $A 9000 "$@"; }
field() { /usr/bin/python3 -c "import json,sys; d=json.loads(sys.argv[1]); print(eval(sys.argv[2], {}, d))" "$1" "$2"; }
near() {  # near WHAT GOT WANT TOL: says how it came out; false if out of tolerance
  if /usr/bin/python3 -c "import sys; g,w,t=map(float,sys.argv[2:5]); sys.exit(0 if abs(g-w)<=t else 1)" "$@"; then
    echo "  $1: $2 (expected $3 +/- $4)"
  else
    echo "  $1: got $2, expected $3 +/- $4"
    return 1
  fi
}
# A case is measured again once if it misses: a probe descheduled for a few ms by another test
# moves a p99 by more than the 1 ms allowed. Two misses fail.
passed=0
check_case() {  # check_case NAME FUNCTION
  "$2" && { passed=$((passed + 1)); return; }
  echo "  $1: out of tolerance; measured again"
  "$2" || fail "$1: out of tolerance twice"
  passed=$((passed + 1))
}

# The bare link, the baseline of every case: measured until its p99 is within 1 ms of its median
# (a quiet moment), at most three times.
for attempt in 1 2 3; do
  bare=$(probe 1000 2)
  echo "bare link: $bare"
  near "bare p99 against its median" "$(field "$bare" "rtt_ms['p99']")" "$(field "$bare" "rtt_ms['median']")" 1 && break
  [ "$attempt" -lt 3 ] || fail "the bare link never had a quiet second (p99 > median + 1 ms three times)"
done

delay_one_way() {  # 1. Delay and uniform jitter one way: the round trip grows by the delay's median and p99.
  emulate out 1 "delay=20,jitter=5,dist=uniform"
  emulate in 2 "delay=0"
  local got
  got=$(probe 1000 5)
  stop_emulators
  echo "20 +/- 5 ms (uniform) out of C: $got; emulators: $(cat "$work/out.json") $(cat "$work/in.json")"
  [ "$(field "$(cat "$work/out.json")" "packets")" -ge 1000 ] || fail "the emulator did not see the probe's 1000 datagrams"
  near "median round trip" "$(field "$got" "rtt_ms['median']")" "$(field "$bare" "rtt_ms['median'] + 20")" 1 &&
    near "p99 round trip" "$(field "$got" "rtt_ms['p99']")" "$(field "$bare" "rtt_ms['p99'] + 20 + 0.98 * 5")" 1
}
check_case "delay and uniform jitter" delay_one_way

delay_both_ways() {  # 2. Both directions, normal jitter: each direction's delay adds up.
  emulate out 1 "delay=10,jitter=2,dist=normal"
  emulate in 2 "delay=15"
  local got
  got=$(probe 1000 5)
  stop_emulators
  echo "10 +/- 2 ms (normal) out, 15 ms in: $got"
  near "median round trip" "$(field "$got" "rtt_ms['median']")" "$(field "$bare" "rtt_ms['median'] + 25")" 1 &&
    near "p99 round trip" "$(field "$got" "rtt_ms['p99']")" "$(field "$bare" "rtt_ms['p99'] + 25 + 2.326 * 2")" 1
}
check_case "delay both ways, normal jitter" delay_both_ways

loss_in() {  # 3. Loss on the way in: 10% of the replies never come (3 standard deviations of 2000).
  emulate out 1 "delay=0"
  emulate in 2 "loss=0.1"
  local got
  got=$(probe 2000 1)
  stop_emulators
  echo "10% loss into C: $got; emulator: $(cat "$work/in.json")"
  near "share received" "$(field "$got" "received / sent")" 0.9 0.02
}
check_case "loss" loss_in

reordering() {  # 4. Jitter wider than the spacing of the datagrams makes later ones overtake.
  emulate out 1 "delay=10,jitter=5"
  emulate in 2 "delay=0"
  local got
  got=$(probe 1000 1)
  stop_emulators
  echo "10 +/- 5 ms, 1 ms apart: $got"
  echo "  reordered: $(field "$got" "reordered") of 1000 (expected more than 100)"
  [ "$(field "$got" "reordered")" -gt 100 ]
}
check_case "reordering" reordering

rate_limit() {  # 5. 50 datagrams of 1000 bytes (1028 on the wire) back to back at 400 kbit/s take
                #    50 x 20.56 ms; the last reply comes that long after the first send.
  emulate out 1 "rate=400"
  emulate in 2 "delay=0"
  local got
  got=$(probe 50 0 1000)
  stop_emulators
  echo "400 kbit/s, 50 x 1000 bytes back to back: $got"
  near "time to the last reply, ms" "$(field "$got" "span_ms")" 1028 50
}
check_case "rate limit" rate_limit

echo "link_emulator: $passed passed, 0 failed"
