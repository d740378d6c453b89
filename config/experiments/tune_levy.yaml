# Tuning (issue 24 item 5, "each strategy at its best parameter"): the Levy walks' alpha and step unit (L+P, L), on the tuning seeds
# 200001-200020, which no other file uses. The rule, declared before the runs: each strategy's
# parameter is the grid point with the lowest RMST to the limit (ties: the first in the file's
# order). baselines.yaml compares every strategy at its pick on fresh seeds;
# experiment/scripts/tuned_picks.py checks that its strategy_settings are these picks.
name: tune_levy
description: "tuning: alpha x the step unit of L+P and L, 10 robots, 8 targets, tuning seeds"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy]
robots: [10]
targets: [8]
alpha: [0.5, 1, 1.5, 2]
factors:
  controller.steps.length_unit_m: [0.5, 1, 2, 4]
x: alpha
trials: 20
first_seed: 200001
max_time_s: 3600
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
