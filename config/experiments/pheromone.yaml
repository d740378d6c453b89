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
