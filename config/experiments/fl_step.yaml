# Sensitivity: the fixed-length baseline's step. 2.786 m is the default (`fixed_step_m: mean`,
# the mean step of the paper's Levy walk; `levyswarm sample-steps --scenario ../paper.yaml
# --summary`); 1 m was the step before it.
name: fl_step
description: FL's search time vs its fixed step, 10 robots, 8 targets
kind: swarm
scenario: ../paper.yaml
strategies: [fixed]
robots: [10]
targets: [8]
factors:
  controller.steps.fixed_step_m: [0.5, 1.0, 2.786, 5.0, 10.0]
x: controller.steps.fixed_step_m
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
