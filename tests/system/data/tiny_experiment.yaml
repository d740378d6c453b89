# A tiny swarm experiment for the system tests: 2 conditions x 2 strategies x 3 trials, short
# limits (some trials are censored on purpose).
name: tiny
description: system-test experiment
kind: swarm
scenario: ../../../config/paper.yaml
strategies: [levy+apf, fixed]
robots: [4]
targets: [2, 3]
x: targets
trials: 3
first_seed: 11
max_time_s: 120
