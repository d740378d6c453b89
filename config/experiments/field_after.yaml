# Departure: what a step becomes after the field lets go of a robot it caught walking. The paper
# does not say; ours draws a fresh step (fresh_step, the interrupted one counted as cut) against
# walking the rest of the interrupted step along the new heading (resume_step). L+P only.
name: field_after
description: "sensitivity: after the field: a fresh step or the rest of the old one, L+P, 10 robots, 8 targets"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf]
robots: [10]
targets: [8]
factors:
  controller.potential_field.after: [fresh_step, resume_step]
x: controller.potential_field.after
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
