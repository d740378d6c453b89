# A small sweep for examples/python/survival.py: L+P, L and FL with 10 robots and 8 targets in
# the paper's arena, 10 seeds each (the paper's Fig. 8 runs 20 per cell).
name: sweep
description: L+P vs L vs FL, 10 robots, 8 targets, 10 seeds (examples/python)
kind: swarm
scenario: ../../config/paper.yaml
strategies: [levy+apf, levy, fixed]
robots: [10]
targets: [8]
x: targets
trials: 10
first_seed: 1
max_time_s: 1200
