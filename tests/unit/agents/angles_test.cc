#include "levyswarm/agents/angles.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace levyswarm {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, TheIntervalIsHalfOpenAtMinusPi) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_EQ(wrap_angle(3 * kPi), kPi);
  EXPECT_EQ(wrap_angle(0.25), 0.25);
}

TEST(WrapAngle, OneTurnAwayIsExact) {
  // Within three half-turns the wrap is a single exact subtraction (the controller's heading
  // errors and the world's bearings live there).
  for (double a = -3 * kPi + 0.01; a < 3 * kPi; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    const double turns = (a - w) / (2 * kPi);
    EXPECT_EQ(turns, std::round(turns)) << a;
  }
}

TEST(WrapAngle, FarAnglesLandInRange) {
  for (double a : {100.0, -100.0, 1e6, -1e6 - 0.5}) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2 * kPi), 0.0, 1e-9 * std::abs(a));
  }
}

}  // namespace
}  // namespace levyswarm
