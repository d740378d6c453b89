# Viswanathan et al. (Nature 401, 911, 1999), the theory behind the paper's eqs. 2-5: one point
# searcher, no obstacles, revisitable targets placed at random in a periodic square, flights of
# uniform direction and length l >= r_v from P(l) ~ l^-mu (l_min = r_v, no upper cut), each
# truncated exactly where a target first comes within r_v. Efficiency eta = finds / distance,
# reported as eta x lambda (1 for a straight line). lambda = 1 / (2 r_v rho) sets the density.
name: theory
description: search efficiency vs the power-law exponent mu (Viswanathan et al. 1999)
kind: theory
mu: [1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.6, 2.7, 2.8, 2.9, 3.0]
lambda_over_rv: [10, 100, 1000]
sensing_range_m: 1.0         # r_v (and l_min)
targets_in_box: 20000        # the periodic square holds this many (side = sqrt(N / rho))
finds_per_trial: 2000        # a trial ends after this many finds ...
max_flights_per_trial: 50000000  # ... or this many flights (then it is reported as censored)
trials: 20
first_seed: 1                # a seed fixes the target field: the same across mu (paired)
# How the report tests (docs/experiments.md, "Statistics"), declared before the runs.
analysis:
  alpha: 0.05               # family-wise error rate of the neighbouring-mu table (Holm)
