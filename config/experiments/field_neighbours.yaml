# Departure: whose force the potential field feels. Eq. 8 has one rho, the distance to a
# neighbour; ours sums the forces of every neighbour within rho_0 (all) against the nearest one's
# alone (nearest). L+P only (the field's strategy), 10 robots, 8 targets.
name: field_neighbours
description: "sensitivity: the field: summed over all neighbours or the nearest one's, L+P, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf]
robots: [10]
targets: [8]
factors:
  controller.potential_field.neighbours: [all, nearest]
x: controller.potential_field.neighbours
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
