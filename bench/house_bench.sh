#!/usr/bin/env bash
# Before/after of a refactoring that must not change behaviour or speed (issue 25): two builds'
# bin folders alternated in one sitting on a quiet machine.
#   - the embedded run's wall time (the result's wall_time_s), 100 robots, 600 s, seed 2;
#   - 100 robot processes, 30 s simulated, seed 2: the world's ms per step (its timing line);
#   - the brain: levyswarm-agent's size, whether it loads Bullet, and its resident memory
#     (VmHWM) 3 s after start with its participant up and no world to answer.
# Every line printed is also checked: each run's hash must equal the first one's.
#
#   bench/house_bench.sh OLD_BIN_DIR NEW_BIN_DIR [EMBEDDED_REPEATS=7] [PROCESS_REPEATS=3] [DOMAIN=170]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
old="$1" new="$2" reps="${3:-7}" preps="${4:-3}" domain="${5:-170}"
scenario="$here/../config/paper.yaml"
hash_of() { sed -n 's/.*"hash":"\([0-9a-f]*\)".*/\1/p'; }
first_hash=""
check_hash() {
  if [ -z "$first_hash" ]; then first_hash="$1"; fi
  if [ "$1" != "$first_hash" ]; then echo "hash $1 differs from $first_hash" >&2; exit 1; fi
}

echo "# embedded: levyswarm run paper.yaml --embedded -q --robots 100 --targets 30 --max-time 600 --seed 2"
for i in $(seq "$reps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    line=$("$bin/levyswarm" run "$scenario" --embedded -q --robots 100 --targets 30 --max-time 600 --seed 2)
    check_hash "$(hash_of <<<"$line")"
    printf 'embedded\t%s\t%s\n' "$which" "$(sed -n 's/.*"wall_time_s":\([0-9.]*\).*/\1/p' <<<"$line")"
  done
done

first_hash=""
echo "# 100 processes: levyswarm run paper.yaml --robots 100 --max-time 30 --seed 2 (the world's timing line)"
for i in $(seq "$preps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    err=$(mktemp)
    line=$("$bin/levyswarm" run "$scenario" --robots 100 --max-time 30 --seed 2 --domain "$domain" 2>"$err")
    check_hash "$(hash_of <<<"$line")"
    printf '100-processes\t%s\t%s\n' "$which" "$(grep -o '[0-9.]* ms per step (median [0-9.]*, p99 [0-9.]*)' "$err" | head -1)"
    rm -f "$err"
  done
done

echo "# the brain's binary"
for which in old new; do
  bin=$old; [ "$which" = new ] && bin=$new
  agent="$bin/levyswarm-agent"
  bullet=$(ldd "$agent" | grep -ci bullet || true)
  "$agent" "$scenario" --id 0 --domain "$domain" -q &
  pid=$!
  sleep 3
  hwm=$(sed -n 's/^VmHWM:\s*//p' "/proc/$pid/status")
  kill -INT "$pid"
  wait "$pid" || true
  printf 'agent\t%s\tsize %s bytes\tBullet libraries %s\tVmHWM %s\n' "$which" "$(stat -c %s "$agent")" "$bullet" "$hwm"
done
