# Where Levy pays off, the revisitable part (issue 24 item 6): Viswanathan's non-destructive
# search, for a swarm. A found target regrows: it emits the repelling pheromone for regrow_s,
# then is findable again, and every find counts; a trial runs to its limit and its measure is
# finds per hour (sensors.targets.regrow_s; docs/experiments.md). The map's 50 x 50 m arena,
# 10 robots, 8 targets spread uniformly or in one patch of 3 m, regrowing after 60 s or 600 s,
# the map's strategies at their defaults (L, FL, BW, CRW, BA; the Levy cap the arena's
# diagonal). Exploratory: 20 seeds per cell, 700001-700020, used by no other file; 1800 s
# per trial. Declared before any trial ran.
name: revisit
description: "revisitable targets: finds per hour, 8 targets regrowing after 60 or 600 s, uniform or one patch, 50 m arena, 10 robots"
kind: swarm
scenario: ../paper.yaml
strategies: [levy, fixed, brownian, crw, ballistic]
robots: [10]
targets: [8]
factors:
  target_patches:
    - {count: 0}
    - {count: 1, radius_m: 3}
  arena:
    - {width_m: 50, height_m: 50}
  controller.steps.max_step_m: [diagonal]
  sensors.targets.regrow_s: [60, 600]
x: sensors.targets.regrow_s
trials: 20
first_seed: 700001
max_time_s: 1800
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's mean finds per hour
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
