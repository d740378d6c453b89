#include "levyswarm/agents/auto_exponent.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace levyswarm::agents {

double mean_free_path_2d(double target_density_per_m2, double sensing_range_m) {
  if (!(target_density_per_m2 > 0.0) || !(sensing_range_m > 0.0))
    throw std::invalid_argument("target density and sensing range must be positive");
  return 1.0 / (2.0 * sensing_range_m * target_density_per_m2);
}

double mean_free_path_3d(double target_density_per_m3, double sensing_range_m) {
  if (!(target_density_per_m3 > 0.0) || !(sensing_range_m > 0.0))
    throw std::invalid_argument("target density and sensing range must be positive");
  return 1.0 / (std::numbers::pi * sensing_range_m * sensing_range_m * target_density_per_m3);
}

double eq5_delta(double lambda_over_rv) {
  const double l = std::log(lambda_over_rv);
  return 1.0 / (l * l);
}

double unclamped_optimal_mu(double lambda_over_rv) { return 2.0 - eq5_delta(lambda_over_rv); }

double mean_flights(double lambda_over_rv, double mu) {
  return std::pow(lambda_over_rv, (mu - 1.0) / 2.0);
}

ExponentChoice optimal_exponent(double lambda_m, double sensing_range_m) {
  if (!(lambda_m > 0.0) || !std::isfinite(lambda_m) || !(sensing_range_m > 0.0) ||
      !std::isfinite(sensing_range_m))
    throw std::invalid_argument("lambda and sensing range must be positive numbers of metres");
  ExponentChoice c;
  c.lambda_m = lambda_m;
  c.ratio = lambda_m / sensing_range_m;
  const double log_ratio = std::log(c.ratio);
  // Eq. 5 only makes sense for lambda >> r_v; below the clamp the optimum is the straight walk.
  if (log_ratio <= 1.0 / std::sqrt(2.0 - kMuMin)) {
    c.delta = 2.0 - kMuMin;
    c.clamped = true;
  } else {
    c.delta = eq5_delta(c.ratio);
  }
  c.mu = 2.0 - c.delta;  // eq. 4
  c.alpha = c.mu - 1.0;
  c.mean_flights = mean_flights(std::max(c.ratio, 1.0), c.mu);
  return c;
}

}  // namespace levyswarm::agents
