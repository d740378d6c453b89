#pragma once
// The idealised search of Viswanathan et al. (Nature 401, 911, 1999), which the paper's eqs. 2-5
// quote: one point searcher in an obstacle-free periodic plane with randomly placed, revisitable
// targets. Each flight has a uniform direction and a length l >= r_v drawn from P(l) ~ l^-mu; it
// is truncated exactly where a target first comes within r_v (the searcher "eats" it and starts
// the next flight from there). Targets stay: the eaten one can be found again once the searcher
// has left its detection disc. Efficiency eta = targets found / distance travelled.

#include <cstdint>

namespace levyswarm::experiment {

struct TheoryParams {
  double mu = 2.0;                 ///< power-law exponent of the flight lengths, mu > 1
  double lambda_over_rv = 100.0;   ///< mean free path over sensing radius, lambda / r_v > 1
  double sensing_range_m = 1.0;    ///< r_v (also l_min), in metres
  int targets_in_box = 20000;      ///< targets in the periodic square (its side follows)
  int finds = 200;                 ///< stop after this many finds ...
  uint64_t max_flights = 50000000; ///< ... or this many flights (then budget_exhausted)
};

struct TheoryResult {
  uint64_t finds = 0;
  uint64_t flights = 0;
  uint64_t truncated_flights = 0;  ///< flights that ended at a target
  uint64_t capped_flights = 0;     ///< flights cut at 1000 box sides without a target
  double distance_m = 0;           ///< total path length, in metres
  double eta_per_m = 0;            ///< finds / distance, per metre
  double eta_lambda = 0;           ///< eta x lambda (dimensionless; 1 for a straight line)
  double box_side_m = 0;           ///< side of the periodic square, in metres
  bool budget_exhausted = false;   ///< max_flights reached before `finds`
};

/// Mean free path lambda = 1 / (2 r_v rho) in metres for the params' ratio and r_v.
double theory_lambda_m(const TheoryParams& p);

/// Runs one seeded search: targets from the stream (seed, "targets"), flights from (seed,
/// "flights"), so that trials of one seed share the target field across mu. Pure; throws
/// std::invalid_argument for out-of-range params.
TheoryResult simulate_viswanathan(const TheoryParams& p, uint64_t seed);

/// Viswanathan's mean-field efficiency (their eq. 2 with the paper's eq. 3), per metre:
/// eta = 1 / (N <l>), N = (lambda/r_v)^((mu-1)/2), <l> the mean flight truncated at lambda.
double mean_field_eta(double mu, double lambda_m, double sensing_range_m);

}  // namespace levyswarm::experiment
