# The exponent sweep: search time vs the stability index alpha of the step generator
# (controller.steps.alpha of ../paper.yaml; the tail is P(l) ~ l^-(alpha+1), so mu = alpha + 1),
# 10 robots, 8 targets, for L+P and L. "auto" picks alpha from the paper's eqs. 3-5 for the
# scenario's target density and sensing range (lambda = 25 m, lambda/r_v = 25: alpha = 0.904).
name: alpha
description: search time vs the Levy exponent alpha, 10 robots, 8 targets
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy]
robots: [10]
targets: [8]
alpha: [0.5, 0.8, 1.0, 1.2, 1.5, 1.8, 2.0, auto]
x: alpha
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
