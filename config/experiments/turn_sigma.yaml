# Departure: the spread of eq. 9's Gaussian turn. The paper gives omega ~ N(0, sigma) without
# sigma; ours is 1.5 rad/s for 1 s, clamped at 3 rad/s, which makes the walk a correlated one
# (E[cos] of a turn 0.32). 0.75 rad/s keeps headings (E[cos] 0.76), 3 rad/s nearly reverses them
# (E[cos] -0.22). The default sits in the middle, so the neighbours along x are each value
# against it. 10 robots, 8 targets; L+P and FL (both turn so).
name: turn_sigma
description: "sensitivity: the turn rate's spread sigma, L+P and FL, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, fixed]
robots: [10]
targets: [8]
factors:
  controller.turn.turn_rate_stddev_radps: [0.75, 1.5, 3]
x: controller.turn.turn_rate_stddev_radps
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
