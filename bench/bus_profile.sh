#!/usr/bin/env bash
# Where a distributed run's CPU goes, per robot-step (issue 23 item 7): runs `levyswarm run`
# with the given flags, records every CPU with `perf record -a` for R seconds once S seconds have
# passed (pick S past the run's discovery, and S + R before its end), and prints the buckets of
# bench/perf_buckets.py with the run's own ms per step.
#
#   bench/bus_profile.sh [-b BIN_DIR] [-s START_S] [-r RECORD_S] [-d DOMAIN] -- RUN FLAGS...
#
# e.g. bench/bus_profile.sh -s 15 -r 10 -- config/paper.yaml --robots 3000 --robots-per-process 30 \
#        --max-time 40 --set lockstep.robots_per_topic=30
# Needs perf (Debian linux-perf) and root, or kernel.perf_event_paranoid <= -1. Everything it
# starts is stopped by pid.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$here/../build/bin"
start=15
record=10
domain=170
while getopts "b:s:r:d:h" opt; do
  case "$opt" in
    b) bin="$OPTARG" ;;
    s) start="$OPTARG" ;;
    r) record="$OPTARG" ;;
    d) domain="$OPTARG" ;;
    h) sed -n '2,12p' "$0"; exit 0 ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
(($# > 0)) || { echo "bus_profile.sh: give the run's flags after --" >&2; exit 2; }
command -v perf >/dev/null || { echo "bus_profile.sh: perf is not installed (apt-get install linux-perf)" >&2; exit 1; }
robots=$(sed -n 's/.*--robots \([0-9]*\).*/\1/p' <<<" $* ")
[[ -n "$robots" ]] || { echo "bus_profile.sh: give --robots N among the run's flags" >&2; exit 2; }

work="$(mktemp -d /tmp/levyswarm-profile.XXXXXX)"
launcher=""
cleanup() {
  if [[ -n "$launcher" ]] && kill -0 "$launcher" 2>/dev/null; then
    local kids
    kids=$(pgrep -P "$launcher" || true)
    kill -INT "$launcher" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$launcher" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$launcher" $kids 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

"$bin/levyswarm" run "$@" --domain "$domain" >"$work/out.json" 2>"$work/err" &
launcher=$!
sleep "$start"
kill -0 "$launcher" 2>/dev/null || { echo "bus_profile.sh: the run ended before the recording:" >&2; tail -3 "$work/err" >&2; exit 1; }
perf record -a -q -o "$work/perf.data" -- sleep "$record" 2>/dev/null
wait "$launcher" || { echo "bus_profile.sh: the run failed:" >&2; tail -3 "$work/err" >&2; exit 1; }
launcher=""
timing=$(grep -m1 'levyswarm-world: timing:' "$work/err" || true)
step_ms=$(sed -n 's/.* s, \([0-9.]*\) ms per step.*/\1/p' <<<"$timing")
[[ -n "$step_ms" ]] || { echo "bus_profile.sh: no timing line from the world (run without -q)" >&2; exit 1; }
echo "# $(nproc) cores, load $(uptime | sed 's/.*average: //'); $timing"
perf report -i "$work/perf.data" --no-children --sort comm,dso,sym -g none --stdio 2>/dev/null >"$work/report.txt"
/usr/bin/python3 "$here/perf_buckets.py" "$work/report.txt" --robots "$robots" --step-ms "$step_ms" --cores "$(nproc)"
