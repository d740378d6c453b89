#include "levyswarm/agents/turning.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace levyswarm::agents {

std::string_view to_string(TurnModel m) {
  switch (m) {
    case TurnModel::kGaussian: return "gaussian";
    case TurnModel::kUniform: return "uniform";
    case TurnModel::kWrappedCauchy: return "wrapped_cauchy";
  }
  return "?";
}

TurnModel turn_model_from_string(std::string_view name) {
  for (TurnModel m : {TurnModel::kGaussian, TurnModel::kUniform, TurnModel::kWrappedCauchy})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("unknown turn model '" + std::string(name) +
                              "' (allowed: gaussian, uniform, wrapped_cauchy)");
}

double draw_wrapped_cauchy(double mean_cosine, Rng& rng) {
  const double u = rng.uniform01();
  const double spread = (1.0 - mean_cosine) / (1.0 + mean_cosine);
  return 2.0 * std::atan(spread * std::tan(std::numbers::pi * (u - 0.5)));
}

void start_walk(SquareWave& wave, double step_m, double speed_mps) {
  wave.level = 1;
  wave.remaining_s = speed_mps > 0.0 ? std::max(0.0, step_m) / speed_mps : 0.0;
}

void start_turn(SquareWave& wave, double duration_s) {
  wave.level = 0;
  wave.remaining_s = std::max(0.0, duration_s);
}

bool advance(SquareWave& wave, double dt_s) {
  if (dt_s > 0.0) wave.remaining_s -= dt_s;
  // A sliver left by rounding of repeated dt subtractions would cost a whole extra tick.
  if (wave.remaining_s > 1e-9) return false;
  wave.remaining_s = 0.0;
  return true;
}

double draw_turn_rate(const TurnParams& p, double max_rate_radps, Rng& rng) {
  const double omega = rng.normal(0.0, p.turn_rate_stddev_radps);
  return std::clamp(omega, -max_rate_radps, max_rate_radps);
}

}  // namespace levyswarm::agents
