# The 3D underwater search (issue 6): time until all targets are found vs the number of AUVs,
# for L+P (Levy + potential field), L (Levy) and FL (fixed length), in the 20 x 20 x 10 m volume
# of ../underwater.yaml (rocks on the seabed, 6 targets near it). Every other parameter is the
# base scenario's, recorded beside the results; nothing here was tuned to make a claim come true.
name: underwater
description: 3D search time vs number of AUVs, 6 targets near the seabed
kind: swarm
scenario: ../underwater.yaml
strategies: [levy+apf, levy, fixed]
robots: [5, 10, 20]
targets: [6]
x: robots
trials: 8                   # per condition and strategy (fewer than the paper's 20: the 3D
                            # physics costs about 10x the planar world per robot-step)
first_seed: 1
max_time_s: 1200            # simulated seconds; a trial that reaches it is kept as censored
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
