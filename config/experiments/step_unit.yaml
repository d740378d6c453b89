# Departure: the length of one unit of the generator's |z|. The paper draws steps from eqs. 10-11
# without a unit; ours is 1 m. The default in the middle: the neighbours along x are each value
# against it. L+P and L (FL's step, the Levy walk's mean, is fl_step.yaml's sweep).
name: step_unit
description: "sensitivity: the Levy step's unit, L+P and L, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy]
robots: [10]
targets: [8]
factors:
  controller.steps.length_unit_m: [0.5, 1, 2]
x: controller.steps.length_unit_m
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
