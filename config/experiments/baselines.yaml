# The fair form of the paper's first claim (issue 24 item 5): every strategy at its best parameter,
# compared on fresh seeds. L+P, L, FL and the baselines the search literature uses: BW (Brownian:
# exponential steps), CRW (a correlated random walk: constant steps, wrapped Cauchy turns) and BA
# (ballistic: straight on until something cuts the walk; no parameter). Each pick is the grid
# point with the lowest RMST on the tuning seeds 200001-200020 (tune_levy.yaml, tune_steps.yaml,
# tune_crw.yaml); experiment/scripts/tuned_picks.py fails the reproduction if these settings are
# not those picks. 100 trials on seeds 300001-300100, used by no other file; written after the
# tuning ran and before any of these trials did.
name: baselines
description: "every strategy at its tuned parameter, 10 robots, 8 targets, 100 fresh seeds"
kind: swarm
scenario: ../paper.yaml
strategies: [levy+apf, levy, fixed, brownian, crw, ballistic]
robots: [10]
targets: [8]
strategy_settings:
  levy+apf: {controller.steps.alpha: 2, controller.steps.length_unit_m: 2}
  levy: {controller.steps.alpha: 1, controller.steps.length_unit_m: 4}
  fixed: {controller.steps.fixed_step_m: 5}
  brownian: {controller.steps.fixed_step_m: 5}
  crw: {controller.turn.mean_cosine: 0.95, controller.steps.fixed_step_m: 1}
trials: 100
first_seed: 300001
max_time_s: 3600
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs: every
# verdict is computed from these, none chosen after seeing the results.
analysis:
  alpha: 0.05               # family-wise error rate of each table (Holm's correction)
  equivalence_margin: 0.15  # "no difference" needs TOST within +/- 15% of B's RMST (A vs B)
  bootstrap_resamples: 10000
  seed: 1                   # of the bootstrap (each comparison mixes in its own name)
