# Where, if anywhere, Levy search pays off for this swarm (issue 24 item 6): the arena's side
# {20, 50, 100} m x sparse or denser targets {2, 8}, 10 robots, for L (the Levy walk, no field),
# FL, BW (Brownian), CRW and BA (ballistic), each at its default parameter (a step of the Levy
# walk's mean for FL, BW and CRW; CRW's mean cosine 0.9). The Levy cap is each arena's diagonal
# (max_step_m: diagonal), so a big arena does not cut Levy's long steps. The 20 obstacles stay 20
# (sparser in a bigger arena). Exploratory: 20 seeds per cell, 400001-400020, used by no other
# file; the limit, 4 h simulated, lets the 100 m searches end. Declared before any trial ran.
# Clustered targets are patches.yaml's (target_patches); revisitable ones (finds per unit time)
# are not simulated yet (docs/experiments.md, "Where Levy pays off").
name: map
description: "where Levy pays off: arena 20 / 50 / 100 m x 2 or 8 targets, L, FL, BW, CRW, BA, 10 robots"
kind: swarm
scenario: ../paper.yaml
strategies: [levy, fixed, brownian, crw, ballistic]
robots: [10]
targets: [2, 8]
factors:
  arena:
    - {width_m: 20, height_m: 20}
    - {width_m: 50, height_m: 50}
    - {width_m: 100, height_m: 100}
  controller.steps.max_step_m: [diagonal]
x: arena
trials: 20
first_seed: 400001
max_time_s: 14400
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
