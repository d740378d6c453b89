# The confirmatory run of the paper's Fig. 9 (fig9.yaml, the exploratory set on seeds 1-20): the
# same conditions, strategies, limit and analysis, 100 trials per cell on seeds 100001-100100,
# which no other experiment file, test, benchmark or preview has used. Declared before any of its
# trials ran; docs/experiments.md's verdicts on the paper's claims come from this set.
name: fig9-confirm
description: "Fig. 9 confirmed: search time vs robots, 8 targets, 100 fresh seeds"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy, fixed]
robots: [1, 2, 5, 10, 20, 30, 50]
targets: [8]
x: robots
trials: 100                 # per condition and strategy: the confirmatory set
first_seed: 100001          # seeds 100001-100100: used by no other file, test or preview
max_time_s: 3600
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
