#include "levyswarm/agents/angles.h"

#include <cmath>
#include <numbers>

namespace levyswarm {

double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (a > -kPi && a <= kPi) return a;
  if (a > kPi && a <= 3 * kPi) return a - kTwoPi;
  if (a > -3 * kPi && a <= -kPi) return a + kTwoPi;
  a = std::fmod(a + kPi, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - kPi;
}

}  // namespace levyswarm
