# Sensitivity: the pheromone model (docs/experiments.md, "Pheromone models") x the signal's
# radius, 10 robots, 8 targets, L+P against FL. Nothing here was tuned to make a claim true.
name: pheromone
description: search time vs pheromone model and radius, 10 robots, 8 targets
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, fixed]
robots: [10]
targets: [8]
factors:
  controller.pheromone.model: [disperse, reflect, avoid, off]
  sensors.targets.pheromone_radius_m: [1.5, 3.0]
x: controller.pheromone.model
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
