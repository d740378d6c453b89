# Sensitivity: a repelling signal that fades (the decay model: avoid while heard, the radius
# halving every half-life), 10 robots, 8 targets, L+P against FL.
name: decay
description: search time vs the pheromone's half-life (decay model), 10 robots, 8 targets
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, fixed]
robots: [10]
targets: [8]
factors:
  controller.pheromone.model: [decay]
  sensors.targets.pheromone_half_life_s: [30, 120, 600]
x: sensors.targets.pheromone_half_life_s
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
