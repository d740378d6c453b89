# Sensitivity: the potential field's strength k_rep x its reach rho_0 (L+P only; k_rep = 0 is the
# field switched off, i.e. strategy L), 10 robots, 8 targets.
name: field
description: search time vs k_rep and rho_0 of the potential field, L+P, 10 robots, 8 targets
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf]
robots: [10]
targets: [8]
factors:
  controller.potential_field.k_rep: [0, 0.5, 2, 8]
  controller.potential_field.rho0_m: [0.75, 1.5]
x: controller.potential_field.k_rep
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
