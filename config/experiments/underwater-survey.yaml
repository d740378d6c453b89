# The 3D underwater search flown as survey AUVs fly (issue 24, item 7): at a constant altitude
# over the seabed, held on the altimeter. underwater.yaml's AUVs roam the whole 10 m column, but
# the targets lie 0.1-0.5 m over the seabed and the sensor reaches 1.5 m, so only a vehicle
# within about 1.5 m of the seabed can detect one: `levyswarm survey config/underwater.yaml
# --altitude 1 --altitude 2` (a lawnmower over every seed's arena, reading the search's own
# sensor) detects every target from 1 m and none from 2 m, and 62 of underwater's 72 trials hit
# their limit. A survey AUV chooses its altitude by its payload's range, as here: 1 m, above
# the 0.8 m depth margin. Everything else is ../underwater.yaml's, the current included.
# Decided before these seeds ran: the altitude, the 3600 s limit and the fresh seeds
# 500001-500020 (used nowhere else); a look at seeds 1-20 with 10 AUVs (L+P 0, L 1, FL 0 of 20
# censored) chose the design, and those seeds are not used here.
name: underwater-survey
description: 3D search time vs AUVs at a 1 m survey altitude, 6 targets
kind: swarm
scenario: ../underwater.yaml
strategies: [levy+apf, levy, fixed]
robots: [5, 10, 20]
targets: [6]
factors:
  controller.survey_altitude_m: [1.0]
x: robots
trials: 20
first_seed: 500001
max_time_s: 3600            # simulated seconds; a trial that reaches it is kept as censored
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
