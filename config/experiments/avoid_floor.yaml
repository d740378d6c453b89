# Departure: the slowest turn away from an obstacle. A Gaussian rate can be near 0, which would
# leave a robot facing the wall it met; ours is at least 1 rad/s. 0 (no floor) and 2 rad/s against
# it, the default in the middle. L+P and FL, 10 robots, 8 targets.
name: avoid_floor
description: "sensitivity: the avoidance turn's floor, L+P and FL, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, fixed]
robots: [10]
targets: [8]
factors:
  controller.avoidance.min_avoid_turn_rate_radps: [0, 1, 2]
x: controller.avoidance.min_avoid_turn_rate_radps
trials: 20
first_seed: 1
max_time_s: 3600
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
