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
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
