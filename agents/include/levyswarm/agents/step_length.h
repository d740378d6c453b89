#pragma once
// Step-length generators for the walking phase (paper eqs. 1-2, 10-11; PAPER-NOTES "Step
// lengths"). A generator returns a signed value z; the step is |z| x length unit, capped.

#include <string>
#include <string_view>

#include "levyswarm/agents/rng.h"

namespace levyswarm::agents {

enum class StepGenerator {
  kMantegna,  ///< the paper's form of Mantegna's algorithm, eqs. 10-11
  kCms,       ///< exact symmetric alpha-stable law (Chambers-Mallows-Stuck)
  kPowerLaw,  ///< truncated power law P(l) ~ l^-mu on [l_min, l_max]
  kFixed,     ///< the fixed-length baseline (FL), and the correlated random walk's steps
  kExponential,  ///< exponential steps of mean fixed_step_m: the Brownian baseline
  kBallistic,    ///< no length: a walk that only a cut ends (obstacle, robot, signal, target)
};

/// Whether g draws Levy steps (mantegna, cms, power-law), not a baseline's.
inline bool is_levy(StepGenerator g) {
  return g == StepGenerator::kMantegna || g == StepGenerator::kCms || g == StepGenerator::kPowerLaw;
}

/// Name used in config and on the command line: "mantegna", "cms", "power-law", "fixed",
/// "exponential", "ballistic".
std::string_view to_string(StepGenerator g);
/// Inverse of to_string; throws std::invalid_argument naming the allowed values.
StepGenerator step_generator_from_string(std::string_view name);

/// What sets the length of one walking phase (the L(t) = 1 period at speed k).
///
/// Mapping between the two exponents: a symmetric alpha-stable law has the tail
/// P(l) ~ l^-(alpha + 1), so a power law with exponent mu corresponds to alpha = mu - 1.
struct StepLengthParams {
  StepGenerator generator = StepGenerator::kMantegna;
  /// Stability index of the mantegna and cms generators, 0 < alpha <= 2 (2 is Gaussian).
  double alpha = 1.0;
  /// Number of summed terms in eq. 11 (the paper uses 100), >= 1.
  int mantegna_n = 100;
  /// Power-law exponent, mu > 1, for kPowerLaw.
  double mu = 2.0;
  /// Smallest and largest raw value of kPowerLaw (dimensionless, in length units); l_max may
  /// be +infinity.
  double power_law_min = 1.0;
  double power_law_max = 1.0e6;
  /// Length of one unit of |z|, in metres.
  double length_unit_m = 1.0;
  /// Cap on one step, in metres (default: the diagonal of the paper's 20 x 20 m arena).
  double max_step_m = 28.28;
  /// Step of the baselines, in metres: FL's and CRW's constant step, Brownian's mean step.
  /// Scenario files default it to mean_step_m of
  /// the Levy generator FL is compared with (config::controller_for).
  double fixed_step_m = 1.0;
};

/// Throws std::invalid_argument with a message naming the field if p is out of range.
void validate(const StepLengthParams& p);

/// The paper's Mantegna form: v = a / |b|^(1/alpha) with a, b ~ N(0, 1) (eq. 10) and
/// z = n^(-1/alpha) * sum of n values of v (eq. 11). Unlike Mantegna's full method it does not
/// rescale a by sigma(alpha), so its scale is not gamma = 1 (see step_length_test).
double sample_mantegna(double alpha, int n, Rng& rng);

/// Exact symmetric alpha-stable variate with characteristic function exp(-|q|^alpha)
/// (gamma = 1 in eq. 1), by Chambers, Mallows and Stuck (1976). alpha = 2 is N(0, 2),
/// alpha = 1 is the standard Cauchy law.
double sample_cms(double alpha, Rng& rng);

/// Truncated power law with density proportional to l^-mu on [l_min, l_max] (inverse CDF);
/// mu > 1, 0 < l_min < l_max (l_max may be infinite). Always positive.
double sample_power_law(double mu, double l_min, double l_max, Rng& rng);

/// Closed-form CDF of the same truncated power law.
double power_law_cdf(double l, double mu, double l_min, double l_max);

/// One raw generator value z as selected by p: signed for mantegna and cms, positive for
/// power-law, and exactly 1 for fixed (one fixed step).
double sample_raw(const StepLengthParams& p, Rng& rng);

/// Length of one walking step in metres: |z| x length_unit_m capped at max_step_m, fixed_step_m
/// for the fixed generator, fixed_step_m x Exp(1) capped for the exponential one: in [0,
/// max_step_m]; +infinity for ballistic (the walk goes on until something cuts it).
double sample_step_m(const StepLengthParams& p, Rng& rng);

/// Draws behind mean_step_m: its standard error is below 1% for the paper's generator.
inline constexpr int kMeanStepSamples = 100000;

/// Mean of sample_step_m(p) (the cap included), in metres: fixed_step_m for the fixed
/// generator, fixed_step_m (1 - exp(-max_step_m / fixed_step_m)) for the exponential one,
/// +infinity for ballistic, else the average of kMeanStepSamples draws of one fixed stream, so
/// every process gets the same bits. Remembered per parameter set (the first call for one costs
/// ~0.2 s).
double mean_step_m(const StepLengthParams& p);

}  // namespace levyswarm::agents
