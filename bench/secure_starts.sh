#!/usr/bin/env bash
# How often a secure start misses an endpoint (docs/security.md, "Known problems"): N rounds of
# `levyswarm run --security` at each --start-gap given, alternated in one sitting. Counts the
# world's starts ("waiting for discovery") and misses ("missing:") from the launcher's stderr;
# one line per run on stdout (TSV), a total per gap at the end.
#
#   bench/secure_starts.sh [-n ROUNDS] [-g "0 0.2"] [-r ROBOTS] [-t DISCOVERY_TIMEOUT_S] [-d DOMAIN]
#
# Each run is bounded by a wall-clock limit and stopped by pid; the keystore is made in a
# temporary folder and removed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${LEVYSWARM_BIN_DIR:-$here/../build/bin}"
rounds=10
gaps="0 0.2"
robots=10
timeout_s=8
domain=61
while getopts "n:g:r:t:d:h" opt; do
  case "$opt" in
    n) rounds="$OPTARG" ;;
    g) gaps="$OPTARG" ;;
    r) robots="$OPTARG" ;;
    t) timeout_s="$OPTARG" ;;
    d) domain="$OPTARG" ;;
    *) sed -n '2,10p' "$0"; exit 2 ;;
  esac
done

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
names=(world beacon)
for ((i = 0; i < robots; i++)); do names+=("agent_$i"); done
"$bin/levyswarm" keys init "$work/keys" >/dev/null
"$bin/levyswarm" keys add "$work/keys" "${names[@]}" >/dev/null

declare -A starts misses failed
printf 'round\tgap_s\texit\tstarts\tmisses\n'
for ((n = 1; n <= rounds; n++)); do
  for g in $gaps; do
    rc=0
    timeout -k 5 300 "$bin/levyswarm" run "$here/../config/paper.yaml" --robots "$robots" --security "$work/keys" \
      --multicast --max-time 5 --discovery-timeout "$timeout_s" --domain "$domain" --start-gap "$g" \
      >"$work/out.json" 2>"$work/err.txt" || rc=$?
    s=$(grep -c "waiting for discovery" "$work/err.txt" || true)
    m=$(grep -c "missing:" "$work/err.txt" || true)
    starts[$g]=$((${starts[$g]:-0} + s))
    misses[$g]=$((${misses[$g]:-0} + m))
    [ "$rc" -eq 0 ] || failed[$g]=$((${failed[$g]:-0} + 1))
    printf '%d\t%s\t%d\t%d\t%d\n' "$n" "$g" "$rc" "$s" "$m"
  done
done
for g in $gaps; do
  echo "# --start-gap $g: ${misses[$g]} misses in ${starts[$g]} starts, ${failed[$g]:-0} of $rounds runs failed"
done
