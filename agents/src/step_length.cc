#include "levyswarm/agents/step_length.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace levyswarm::agents {

std::string_view to_string(StepGenerator g) {
  switch (g) {
    case StepGenerator::kMantegna: return "mantegna";
    case StepGenerator::kCms: return "cms";
    case StepGenerator::kPowerLaw: return "power-law";
    case StepGenerator::kFixed: return "fixed";
    case StepGenerator::kExponential: return "exponential";
    case StepGenerator::kBallistic: return "ballistic";
  }
  return "?";
}

StepGenerator step_generator_from_string(std::string_view name) {
  if (name == "mantegna") return StepGenerator::kMantegna;
  if (name == "cms") return StepGenerator::kCms;
  if (name == "power-law") return StepGenerator::kPowerLaw;
  if (name == "fixed") return StepGenerator::kFixed;
  if (name == "exponential") return StepGenerator::kExponential;
  if (name == "ballistic") return StepGenerator::kBallistic;
  throw std::invalid_argument("unknown step generator '" + std::string(name) +
                              "' (allowed: mantegna, cms, power-law, fixed, exponential, ballistic)");
}

void validate(const StepLengthParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(p.alpha > 0.0 && p.alpha <= 2.0)) fail("alpha must be in (0, 2]");
  if (p.mantegna_n < 1 || p.mantegna_n > 100000) fail("mantegna_n must be in [1, 100000]");
  if (!(p.mu > 1.0 && p.mu <= 10.0)) fail("mu must be in (1, 10]");
  if (!(p.power_law_min > 0.0 && std::isfinite(p.power_law_min)))
    fail("power_law_min must be a positive number");
  if (!(p.power_law_max > p.power_law_min)) fail("power_law_max must exceed power_law_min");
  if (!(p.length_unit_m > 0.0 && std::isfinite(p.length_unit_m)))
    fail("length_unit_m must be a positive number of metres");
  if (!(p.max_step_m > 0.0 && std::isfinite(p.max_step_m)))
    fail("max_step_m must be a positive number of metres");
  if (!(p.fixed_step_m > 0.0 && p.fixed_step_m <= p.max_step_m))
    fail("fixed_step_m must be in (0, max_step_m]");
}

double sample_mantegna(double alpha, int n, Rng& rng) {
  const double inv_alpha = 1.0 / alpha;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = rng.normal();
    double b = std::abs(rng.normal());
    // b == 0 would divide by zero; for alpha < 1 a tiny b can still overflow v to +-inf
    // (probability ~1e-154 per draw), which sample_step_m caps like any huge step.
    if (b < std::numeric_limits<double>::min()) b = std::numeric_limits<double>::min();
    sum += a / std::pow(b, inv_alpha);  // eq. 10
  }
  return sum / std::pow(static_cast<double>(n), inv_alpha);  // eq. 11
}

double sample_cms(double alpha, Rng& rng) {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  // V uniform on (-pi/2, pi/2), W exponential with mean 1.
  double v = rng.uniform(-kHalfPi, kHalfPi);
  if (v <= -kHalfPi) v = std::nextafter(-kHalfPi, 0.0);
  const double w = rng.exponential();
  if (alpha == 1.0) return std::tan(v);
  const double av = alpha * v;
  return std::sin(av) / std::pow(std::cos(v), 1.0 / alpha) *
         std::pow(std::cos(v - av) / w, (1.0 - alpha) / alpha);
}

double sample_power_law(double mu, double l_min, double l_max, Rng& rng) {
  const double u = rng.uniform01();
  const double e = 1.0 - mu;  // < 0
  // Fraction of the untruncated tail that [l_min, l_max] keeps: 1 - (l_max/l_min)^(1-mu).
  const double kept = std::isfinite(l_max) ? 1.0 - std::pow(l_max / l_min, e) : 1.0;
  const double l = l_min * std::pow(1.0 - u * kept, 1.0 / e);
  return std::isfinite(l_max) ? std::min(l, l_max) : l;
}

double power_law_cdf(double l, double mu, double l_min, double l_max) {
  if (l <= l_min) return 0.0;
  if (l >= l_max) return 1.0;
  const double e = 1.0 - mu;
  const double kept = std::isfinite(l_max) ? 1.0 - std::pow(l_max / l_min, e) : 1.0;
  return (1.0 - std::pow(l / l_min, e)) / kept;
}

double sample_raw(const StepLengthParams& p, Rng& rng) {
  switch (p.generator) {
    case StepGenerator::kMantegna: return sample_mantegna(p.alpha, p.mantegna_n, rng);
    case StepGenerator::kCms: return sample_cms(p.alpha, rng);
    case StepGenerator::kPowerLaw:
      return sample_power_law(p.mu, p.power_law_min, p.power_law_max, rng);
    case StepGenerator::kFixed: return 1.0;
    case StepGenerator::kExponential: return rng.exponential();
    case StepGenerator::kBallistic: return std::numeric_limits<double>::infinity();
  }
  return 1.0;
}

double sample_step_m(const StepLengthParams& p, Rng& rng) {
  if (p.generator == StepGenerator::kFixed) return std::min(p.fixed_step_m, p.max_step_m);
  if (p.generator == StepGenerator::kBallistic) return std::numeric_limits<double>::infinity();
  const double z = std::abs(sample_raw(p, rng));
  const double unit = p.generator == StepGenerator::kExponential ? p.fixed_step_m : p.length_unit_m;
  const double step = z * unit;
  // A NaN (impossible for valid params) or huge value becomes the cap, never a bad command.
  if (!(step < p.max_step_m)) return p.max_step_m;
  return step;
}

double mean_step_m(const StepLengthParams& p) {
  if (p.generator == StepGenerator::kFixed) return std::min(p.fixed_step_m, p.max_step_m);
  if (p.generator == StepGenerator::kExponential)
    return p.fixed_step_m * -std::expm1(-p.max_step_m / p.fixed_step_m);
  if (p.generator == StepGenerator::kBallistic) return std::numeric_limits<double>::infinity();
  using Key = std::tuple<int, double, int, double, double, double, double, double>;
  const Key key{static_cast<int>(p.generator), p.alpha, p.mantegna_n, p.mu, p.power_law_min,
                p.power_law_max, p.length_unit_m, p.max_step_m};
  static std::mutex mutex;
  static std::map<Key, double> known;
  std::lock_guard lock(mutex);
  if (auto it = known.find(key); it != known.end()) return it->second;
  // A stream of its own, never a robot's: the estimate is the same in every process.
  Rng rng(named_stream_seed(0, "agents/mean_step"));
  double sum = 0.0;
  for (int i = 0; i < kMeanStepSamples; ++i) sum += sample_step_m(p, rng);
  const double mean = sum / kMeanStepSamples;
  known.emplace(key, mean);
  return mean;
}

}  // namespace levyswarm::agents
