#pragma once
// The L(t) square-wave oscillator and the Gaussian turn rate of eq. 9.
//
// L(t) = 1 while the robot walks a step at speed k, 0 while it turns at rate omega. The length of
// the on-phase comes from a step-length generator (Levy) or is constant (fixed-length walk).

#include <cstdint>
#include <string_view>

#include "levyswarm/agents/rng.h"

namespace levyswarm::agents {

/// The turn between two steps (2D; a 3D step's direction is isotropic already).
enum class TurnModel : uint8_t {
  kGaussian,  ///< eq. 9: omega ~ N(0, sigma) for turn_duration_s (clamped at the turn rate's
              ///< bound), so successive steps are correlated (E[cos] ~ 0.32 at the defaults)
  kUniform,   ///< to a heading uniform on [-pi, pi) at the fastest rate: uncorrelated steps, the
              ///< textbook Levy walk's turn (sigma and duration unused)
  kWrappedCauchy,  ///< to a heading drawn from the wrapped Cauchy law of mean cosine
                   ///< mean_cosine, at the fastest rate: the correlated random walk's turn
};
/// "gaussian", "uniform", "wrapped_cauchy".
std::string_view to_string(TurnModel m);
/// Inverse of to_string; throws std::invalid_argument naming the allowed values.
TurnModel turn_model_from_string(std::string_view name);

struct TurnParams {
  TurnModel model = TurnModel::kGaussian;
  /// kWrappedCauchy: E[cos] of a turn, in [0, 1) (0: uniform; near 1: nearly straight on).
  double mean_cosine = 0.9;
  /// Standard deviation of the turn rate omega drawn for each turn phase, in radians per second.
  double turn_rate_stddev_radps = 1.5;
  /// Duration of the L(t) = 0 phase, in seconds.
  double turn_duration_s = 1.0;
};

/// State of the square wave L(t).
struct SquareWave {
  int level = 1;             ///< L(t): 1 walking, 0 turning
  double remaining_s = 0.0;  ///< time left in the current phase, in seconds
};

/// Starts an on-phase (L = 1) that covers step_m metres at speed_mps.
void start_walk(SquareWave& wave, double step_m, double speed_mps);

/// Starts an off-phase (L = 0) of the given duration.
void start_turn(SquareWave& wave, double duration_s);

/// Advances the wave by dt_s (clamped at the phase's end); returns true once the phase is over.
bool advance(SquareWave& wave, double dt_s);

/// A turn angle of the wrapped Cauchy law with E[cos] = mean_cosine (Fisher 1993: 2 atan of a
/// scaled tan of a uniform angle), in (-pi, pi), in radians.
double draw_wrapped_cauchy(double mean_cosine, Rng& rng);

/// omega for one turn phase: N(0, turn_rate_stddev) (eq. 9), clamped to +-max_rate_radps.
double draw_turn_rate(const TurnParams& p, double max_rate_radps, Rng& rng);

}  // namespace levyswarm::agents
