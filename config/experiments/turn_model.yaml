# Departure: the shape of the turn. eq. 9's Gaussian rate for 1 s (gaussian, ours) against a turn
# to a heading uniform on [-pi, pi) (uniform: E[cos] 0, the textbook Levy walk, whose steps are
# uncorrelated). 10 robots, 8 targets; L+P, L and FL.
name: turn_model
description: "sensitivity: the turn: eq. 9's Gaussian rate or a uniform heading, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy, fixed]
robots: [10]
targets: [8]
factors:
  controller.turn.model: [gaussian, uniform]
x: controller.turn.model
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
