# Sensitivity: sensing through obstacles or not (docs/experiments.md, "What the sensors see"),
# 10 robots, 8 targets, every strategy.
name: occlusion
description: search time with and without line of sight for the neighbour and target sensors
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy, fixed]
robots: [10]
targets: [8]
factors:
  sensors.targets.line_of_sight: [true, false]
  sensors.neighbours.line_of_sight: [true, false]
x: sensors.targets.line_of_sight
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
