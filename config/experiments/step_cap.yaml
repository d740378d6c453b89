# Departure: the cap on a Levy step. The paper has none; ours is the arena's diagonal, 28.28 m
# (walls cut a longer step anyway). The default in the middle: the neighbours along x are each
# value against it. L+P and L.
name: step_cap
description: "sensitivity: the Levy step's cap, L+P and L, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy]
robots: [10]
targets: [8]
factors:
  controller.steps.max_step_m: [10, 28.28, 100]
x: controller.steps.max_step_m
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
