# Departure: how long eq. 9's turn lasts. The paper gives no duration; ours is 1 s. At sigma 1.5
# rad/s, 0.5 s gives E[cos] 0.77, 2 s 0.03 (nearly uncorrelated). The default in the middle: the
# neighbours along x are each value against it. 10 robots, 8 targets; L+P and FL.
name: turn_duration
description: "sensitivity: the turn's duration, L+P and FL, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, fixed]
robots: [10]
targets: [8]
factors:
  controller.turn.turn_duration_s: [0.5, 1, 2]
x: controller.turn.turn_duration_s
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
