#!/usr/bin/env bash
# What a Python brain costs (issue 27), on a quiet machine, C++ and Python alternated:
#   A. embedded, 100 robots, 15 s (469 steps, both brains): wall time, real-time factor, and the cost per
#      robot-step (wall time / (steps x robots)); the paper's controller against
#      examples/python/ballistic.py;
#   B. 100 robot processes (one interpreter each), 30 s simulated: the world's ms per step;
#   C. the ballistic example against the nearest C++ rule (FL with the 28.28 m cap as its step)
#      on seeds 1-10: search time and hash of each.
#
#   bench/python_brain.sh BIN_DIR [EMBEDDED_REPEATS=5] [PROCESS_REPEATS=3] [DOMAIN=171]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$1" reps="${2:-5}" preps="${3:-3}" domain="${4:-171}"
root="$here/.."
scenario="$root/config/paper.yaml"
ballistic="python:$root/examples/python/ballistic.py:Ballistic"
field() { sed -n "s/.*\"$1\":\([0-9.]*\).*/\1/p"; }

echo "# A. embedded: levyswarm run paper.yaml --embedded -q --robots 100 --targets 30 --max-time 15 --seed 2 [--brain $ballistic]"
printf 'brain\twall_s\tsteps\treal_time_x\tus_per_robot_step\n'
for i in $(seq "$reps"); do
  for which in c++ python; do
    extra=(); [ "$which" = python ] && extra=(--brain "$ballistic")
    line=$("$bin/levyswarm" run "$scenario" --embedded -q --robots 100 --targets 30 --max-time 15 --seed 2 "${extra[@]}")
    wall=$(field wall_time_s <<<"$line") steps=$(field steps <<<"$line") sim=$(field sim_time_s <<<"$line")
    awk -v w="$which" -v wall="$wall" -v steps="$steps" -v sim="$sim" \
      'BEGIN { printf "%s\t%.3f\t%d\t%.1f\t%.2f\n", w, wall, steps, sim / wall, 1e6 * wall / (steps * 100) }'
  done
done

echo "# B. 100 processes: levyswarm run paper.yaml --robots 100 --max-time 30 --seed 2 [--brain ...] (the world's timing line)"
for i in $(seq "$preps"); do
  for which in c++ python; do
    extra=(); [ "$which" = python ] && extra=(--brain "$ballistic")
    err=$(mktemp)
    "$bin/levyswarm" run "$scenario" --robots 100 --max-time 30 --seed 2 --domain "$domain" "${extra[@]}" 2>"$err" >/dev/null
    printf '100-processes\t%s\t%s\n' "$which" "$(grep -o '[0-9.]* ms per step (median [0-9.]*, p99 [0-9.]*)' "$err" | head -1)"
    rm -f "$err"
  done
done

echo "# C. seeds 1-10, 10 robots, 8 targets, 3600 s: the Python ballistic walk vs C++ FL (step 28.28 m)"
printf 'seed\tpython_ballistic_s\tcpp_fl_28m_s\tpython_hash\tcpp_hash\n'
for seed in $(seq 1 10); do
  p=$("$bin/levyswarm" run "$scenario" --embedded -q --seed "$seed" --max-time 3600 --brain "$ballistic")
  c=$("$bin/levyswarm" run "$scenario" --embedded -q --seed "$seed" --max-time 3600 --strategy fixed \
        --set controller.steps.fixed_step_m=28.28)
  printf '%s\t%s%s\t%s%s\t%s\t%s\n' "$seed" "$(field search_time_s <<<"$p")" "$(grep -q '"all_found":false' <<<"$p" && echo '+' || true)" \
    "$(field search_time_s <<<"$c")" "$(grep -q '"all_found":false' <<<"$c" && echo '+' || true)" \
    "$(sed -n 's/.*"hash":"\([0-9a-f]*\)".*/\1/p' <<<"$p")" "$(sed -n 's/.*"hash":"\([0-9a-f]*\)".*/\1/p' <<<"$c")"
done
echo "# (+: censored at the limit)"
