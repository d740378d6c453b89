# Sensitivity: the robots' sense-to-act latency (lockstep.actuation_delay_steps d: the command
# computed from control step k's sensors acts at step k + d; 32 ms control steps), 10 robots,
# 8 targets, L+P against FL. d is what a slow link lets the distributed lockstep keep in flight
# (docs/multi-host.md), so this says what choosing it does to the search.
name: delay
description: search time vs the actuation delay d (control steps of 32 ms), 10 robots, 8 targets
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, fixed]
robots: [10]
targets: [8]
factors:
  lockstep.actuation_delay_steps: [0, 1, 2, 4, 8]
x: lockstep.actuation_delay_steps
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
