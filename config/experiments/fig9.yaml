# The paper's Fig. 9 (section V): time until all 8 targets are found vs the number of robots, for
# L+P, L and FL. Every other parameter is the base scenario's (../paper.yaml, recorded beside the
# results as scenario.yaml); nothing here was tuned to make a claim come true.
name: fig9
description: search time vs number of robots, 8 targets (paper Fig. 9)
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy, fixed]
robots: [1, 2, 5, 10, 20, 30, 50]
targets: [8]
x: robots
trials: 20
first_seed: 1
max_time_s: 3600
