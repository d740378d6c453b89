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
    c.delta = 1.0 / (log_ratio * log_ratio);  // eq. 5
  }
  c.mu = 2.0 - c.delta;  // eq. 4
  c.alpha = c.mu - 1.0;
  c.mean_flights = std::pow(std::max(c.ratio, 1.0), (c.mu - 1.0) / 2.0);  // eq. 3
  return c;
}

}  // namespace levyswarm::agents
