# Where Levy pays off, the clustered part (issue 24 item 6): the same 8 targets spread uniformly
# or gathered in 4, 2 or 1 patches of 3 m radius (target_patches: each patch's centre drawn over
# the free space, target j in patch j mod count), in the map's 50 x 50 m arena, 10 robots, for
# the map's strategies at their defaults (L, FL, BW, CRW, BA; the Levy cap the arena's
# diagonal). The theory the paper cites puts Levy's edge with patchy and revisitable targets; a
# found target here vanishes, as in the paper. Exploratory: 20 seeds per cell, 600001-600020,
# used by no other file; the map's 4 h limit. Declared before any trial ran.
name: patches
description: "clustered targets: 8 targets uniform or in 4 / 2 / 1 patches of 3 m, 50 m arena, 10 robots"
kind: swarm
scenario: ../paper.yaml
strategies: [levy, fixed, brownian, crw, ballistic]
robots: [10]
targets: [8]
factors:
  target_patches:
    - {count: 0}
    - {count: 4, radius_m: 3}
    - {count: 2, radius_m: 3}
    - {count: 1, radius_m: 3}
  arena:
    - {width_m: 50, height_m: 50}
  controller.steps.max_step_m: [diagonal]
x: target_patches
trials: 20
first_seed: 600001
max_time_s: 14400
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
