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
