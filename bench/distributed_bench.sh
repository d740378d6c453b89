#!/usr/bin/env bash
# Distributed benchmark (issue 4, part 7): `levyswarm run` with one process per robot (or per
# group of robots), per physics step wall time, real-time factor at the scenario's dt, time from
# launch to the first step, RSS per agent process, and the distributed / embedded ratio on the
# same trial. One line per run on stdout (TSV), a summary per configuration at the end.
#
#   bench/distributed_bench.sh [-b BIN_DIR] [-s SCENARIO] [-r "10 50 100 200"] [-n REPEATS]
#                              [-c CONTROL_PERIOD] [-k ROBOTS_PER_PROCESS] [-t MAX_TIME_S]
#                              [-d FIRST_DOMAIN] [-w WALL_LIMIT_S] [-e] [-- EXTRA RUN FLAGS]
#
# Every run has its own DDS domain (two apart: with 100+ participants a domain's ports spill
# into the next one's) and is bounded by --max-time and a wall-clock limit. Everything it starts
# is stopped by pid; /dev/shm is compared before and after.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${LEVYSWARM_BIN_DIR:-$here/../build/bin}"
scenario="$here/../config/paper.yaml"
robots_list="10 50 100 200"
repeats=1
period=1
per_process=1
max_time=60
domain=150
wall_limit=300
embedded=1
while getopts "b:s:r:n:c:k:t:d:w:eh" opt; do
  case "$opt" in
    b) bin="$OPTARG" ;;
    s) scenario="$OPTARG" ;;
    r) robots_list="$OPTARG" ;;
    n) repeats="$OPTARG" ;;
    c) period="$OPTARG" ;;
    k) per_process="$OPTARG" ;;
    t) max_time="$OPTARG" ;;
    d) domain="$OPTARG" ;;
    w) wall_limit="$OPTARG" ;;
    e) embedded=0 ;;
    h) sed -n '2,13p' "$0"; exit 0 ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
extra=("$@")
levyswarm="$bin/levyswarm"
[[ -x "$levyswarm" && -x "$bin/levyswarm-agent" ]] || { echo "no levyswarm binaries in $bin" >&2; exit 1; }

work="$(mktemp -d /tmp/levyswarm-bench.XXXXXX)"
launcher_pid=""
sampler_pid=""
declare -A started=()  # every pid this script saw under the launcher

# Children of the launcher (world, beacon, agents), remembered so that they can be killed by pid.
children_of() { pgrep -P "$1" 2>/dev/null || true; }

cleanup() {
  [[ -n "$sampler_pid" ]] && kill "$sampler_pid" 2>/dev/null || true
  if [[ -n "$launcher_pid" ]] && kill -0 "$launcher_pid" 2>/dev/null; then
    for p in $(children_of "$launcher_pid"); do started[$p]=1; done
    kill -INT "$launcher_pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$launcher_pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$launcher_pid" 2>/dev/null || true
  fi
  for p in "${!started[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  launcher_pid=""
  sampler_pid=""
  started=()
}
trap 'cleanup; rm -rf "$work"' EXIT
trap 'exit 130' INT TERM

# Samples VmRSS (KiB) of every levyswarm-agent child of $1 every second into $2 (one line per
# sample: the values separated by spaces); the children's pids go to $3.
sample_rss() {
  local launcher=$1 out=$2 pids=$3
  while kill -0 "$launcher" 2>/dev/null; do
    local line=""
    for p in $(children_of "$launcher"); do
      echo "$p" >>"$pids"
      [[ "$(cat /proc/$p/comm 2>/dev/null)" == levyswarm-agent ]] || continue
      local kb
      kb=$(awk '/^VmRSS:/ {print $2}' /proc/$p/status 2>/dev/null || true)
      [[ -n "$kb" ]] && line+="$kb "
    done
    [[ -n "$line" ]] && echo "$line" >>"$out"
    sleep 1
  done
}

# Removes Fast DDS files that appeared in /dev/shm since the listing $1 and have no live owner
# (a killed process leaves them): segments whose lock file nobody holds, data-sharing files of a
# dead pid. Prints how many; a clean run removes none.
# Port files ($2: the run's domain) count only in the two domains' port ranges the run used.
remove_stale_shm() {
  local n=0 f pid b port lo=$((7400 + 250 * $2)) hi=$((7400 + 250 * ($2 + 2)))
  while read -r f; do
    [[ -e "/dev/shm/$f" ]] || continue
    case "$f" in
      fast_datasharing_*)
        b=$(cut -d_ -f3 <<<"$f")
        pid=$((16#$(cut -d. -f6 <<<"$b")$(cut -d. -f5 <<<"$b")))
        kill -0 "$pid" 2>/dev/null && continue ;;
      fastrtps_port* | sem.fastrtps_port*)
        port=$(sed 's/[^0-9]*\([0-9]*\).*/\1/' <<<"$f")
        (( port >= lo && port < hi )) || continue
        b="/dev/shm/fastrtps_port$port"
        [[ -e "${b}_el" ]] && ! flock -n -x "${b}_el" true && continue ;;
      fastrtps_*)
        b="/dev/shm/${f%_el}"
        [[ -e "${b}_el" ]] && flock -n -x "${b}_el" true || continue ;;
      *) continue ;;
    esac
    rm -f "/dev/shm/$f" && n=$((n + 1))
  done < <(ls /dev/shm | sort | comm -13 "$1" -)
  echo "$n"
}

json_field() { sed -n "s/.*\"$2\":\\([^,}]*\\).*/\\1/p" <<<"$1" | tr -d '"'; }

echo "# $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), load: $(uptime | sed 's/.*average: //')" >&2
shm_before="$work/shm_before"
ls /dev/shm | sort >"$shm_before"

printf "robots\tprocesses\tperiod\trun\tok\tsteps\tstep_ms\tstep_ms_median\tstep_ms_p99\trtf\tfirst_step_s\trss_mib_median\trss_mib_max\tembedded_ms\tratio\thash_equal\n"
for robots in $robots_list; do
  processes=$(((robots + per_process - 1) / per_process))
  embedded_ms=""
  embedded_hash=""
  if [[ $embedded == 1 ]]; then
    ejson=$("$levyswarm" run "$scenario" --embedded -q --robots "$robots" --max-time "$max_time" \
            --control-period "$period" "${extra[@]}")
    esteps=$(json_field "$ejson" steps)
    ewall=$(json_field "$ejson" wall_time_s)
    embedded_ms=$(awk -v w="$ewall" -v s="$esteps" 'BEGIN {printf "%.3f", 1e3 * w / s}')
    embedded_hash=$(json_field "$ejson" hash)
  fi
  for run in $(seq "$repeats"); do
    out="$work/out" err="$work/err" rss="$work/rss" pids="$work/pids"
    : >"$out"; : >"$err"; : >"$rss"; : >"$pids"
    t0=$(date +%s.%N)
    "$levyswarm" run "$scenario" --robots "$robots" --max-time "$max_time" \
      --control-period "$period" --robots-per-process "$per_process" --domain "$domain" \
      "${extra[@]}" >"$out" 2>"$err" &
    launcher_pid=$!
    sample_rss "$launcher_pid" "$rss" "$pids" &
    sampler_pid=$!
    ok=1
    for _ in $(seq $((wall_limit * 5))); do
      kill -0 "$launcher_pid" 2>/dev/null || break
      sleep 0.2
    done
    if kill -0 "$launcher_pid" 2>/dev/null; then
      ok=0
      echo "robots $robots run $run: still running after $wall_limit s, stopped" >&2
    fi
    while read -r p; do started[$p]=1; done <"$pids"
    cleanup
    wait 2>/dev/null || true
    stale=$(remove_stale_shm "$shm_before" "$domain")
    [[ $stale == 0 ]] || echo "robots $robots run $run: WARNING: removed $stale stale files from /dev/shm" >&2
    json=$(head -n 1 "$out")
    [[ -z "$json" ]] && ok=0
    # The world's timing line (absent from binaries older than the benchmark: "-" columns).
    timing=$(grep -m1 'levyswarm-world: timing:' "$err" || true)
    if [[ $ok == 0 ]]; then
      echo "robots $robots run $run failed; last lines of stderr:" >&2
      tail -n 5 "$err" >&2
    fi
    steps=$(json_field "$json" steps)
    wall=$(json_field "$json" wall_time_s)
    hash=$(json_field "$json" hash)
    read -r first_unix median p99 < <(sed -n \
      's/.*(unix \([0-9.]*\)).*(median \([0-9.]*\), p99 \([0-9.]*\)).*/\1 \2 \3/p' <<<"$timing") || true
    # RSS of a running agent: the last sample taken before the end of the run.
    read -r rss_med rss_max < <(tail -n 2 "$rss" | head -n 1 | tr ' ' '\n' | grep . | sort -n |
      awk '{v[NR] = $1} END {if (NR) printf "%.1f %.1f\n", v[int((NR + 1) / 2)] / 1024, v[NR] / 1024; else print "- -"}') || true
    awk -v r="$robots" -v pr="$processes" -v c="$period" -v run="$run" -v ok="$ok" \
        -v steps="${steps:-0}" -v wall="${wall:-0}" -v med="${median:--}" -v p99="${p99:--}" \
        -v t0="$t0" -v first="${first_unix:-0}" -v rm="${rss_med:--}" -v rx="${rss_max:--}" \
        -v em="${embedded_ms:--}" -v h="${hash:-}" -v eh="${embedded_hash:-}" -v dt_ms=32 'BEGIN {
      ms = steps ? 1e3 * wall / steps : 0
      printf "%d\t%d\t%d\t%d\t%d\t%d\t%.3f\t%s\t%s\t%.1f\t%.2f\t%s\t%s\t%s\t%s\t%s\n", r, pr, c, run,
             ok, steps, ms, med, p99, ms ? dt_ms / ms : 0, first ? first - t0 : -1, rm, rx, em,
             (em != "-" && ms) ? sprintf("%.2f", ms / em) : "-", eh == "" ? "-" : (h == eh ? "yes" : "NO")
    }'
    domain=$((domain + 2))
  done
done

shm_after="$work/shm_after"
ls /dev/shm | sort >"$shm_after"
left=$(comm -13 "$shm_before" "$shm_after" | wc -l)
echo "# /dev/shm: $(wc -l <"$shm_before") entries before, $(wc -l <"$shm_after") after ($left new)" >&2
[[ $left == 0 ]] || { comm -13 "$shm_before" "$shm_after" | head >&2; exit 3; }
