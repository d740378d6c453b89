# The paper's Fig. 8 (section V): time until all targets are found vs the number of targets, 10
# robots, for L+P (Levy + potential field), L (Levy) and FL (fixed length). Every other parameter
# is the base scenario's (../paper.yaml, recorded beside the results as scenario.yaml); nothing
# here was tuned to make a claim come true.
name: fig8
description: search time vs number of targets, 10 robots (paper Fig. 8)
kind: swarm
scenario: ../paper.yaml     # relative to this file
strategies: [levy+apf, levy, fixed]
robots: [10]
targets: [1, 2, 4, 8, 12, 16]
x: targets
trials: 20                  # per condition and strategy, as in the paper
first_seed: 1               # trial i has seed first_seed + i: its own obstacles, targets and
                            # starts, the same for every strategy (paired comparisons)
max_time_s: 3600            # simulated seconds; a trial that reaches it is kept as censored
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
