// The 3D walk of the underwater world (ControllerParams::three_d).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "levyswarm/agents/controller.h"

namespace levyswarm::agents {
namespace {

constexpr double kDt = 0.128;

TEST(Directions, AreIsotropicOnTheSphere) {
  Rng rng(11);
  const int n = 200000;
  double z2 = 0.0, z = 0.0, x2 = 0.0, norm_err = 0.0;
  for (int k = 0; k < n; ++k) {
    const Direction3 d = sample_isotropic_direction(rng);
    z2 += d.z * d.z;
    x2 += d.x * d.x;
    z += d.z;
    norm_err = std::max(norm_err, std::abs(d.x * d.x + d.y * d.y + d.z * d.z - 1.0));
  }
  EXPECT_NEAR(z2 / n, 1.0 / 3.0, 0.01);
  EXPECT_NEAR(x2 / n, 1.0 / 3.0, 0.01);
  EXPECT_NEAR(z / n, 0.0, 0.01);
  EXPECT_LT(norm_err, 1e-12);
  // The check can fail: a uniform polar angle gives <z^2> = 1/2.
  double polar = 0.0;
  for (int k = 0; k < n; ++k) {
    const double theta = rng.uniform(0.0, std::numbers::pi);
    polar += std::cos(theta) * std::cos(theta);
  }
  EXPECT_GT(std::abs(polar / n - 1.0 / 3.0), 0.1);
}

ControllerParams params_3d(Strategy s = Strategy::kLevy) {
  ControllerParams p = preset(s);
  p.three_d = true;
  p.speed_mps = 0.5;
  p.max_vertical_mps = 0.3;
  p.max_turn_rate_radps = 1.0;
  p.depth_margin_m = 1.0;
  return p;
}

SensorFrame open_water(double below = 5.0, double above = 5.0) {
  SensorFrame f;
  f.ir_max_range_m = 2.0;
  f.ir_ranges_m.assign(6, 2.0);
  f.clearance_below_m = below;
  f.clearance_above_m = above;
  return f;
}

TEST(Walk3d, StepsMoveVerticallyWithinLimits) {
  const ControllerParams p = params_3d();
  ControllerState s;
  Rng rng(5);
  double max_vertical = 0.0, max_linear = 0.0;
  int walking = 0;
  for (int k = 0; k < 20000; ++k) {
    const MotionCommand c = step(p, s, open_water(), kDt, rng);
    max_vertical = std::max(max_vertical, std::abs(c.vertical_mps));
    max_linear = std::max(max_linear, c.linear_mps);
    if (s.mode == Mode::kCollisionAvoidance) {
      ++walking;
      // Along the step's direction: speed * (sqrt(1 - dz^2), dz).
      EXPECT_NEAR(std::hypot(c.linear_mps, c.vertical_mps), s.walk_speed_mps, 1e-12);
    }
  }
  EXPECT_GT(walking, 1000);
  EXPECT_LE(max_vertical, p.max_vertical_mps + 1e-12);
  EXPECT_GT(max_vertical, 0.25);  // steps do go up and down
  EXPECT_LE(max_linear, p.speed_mps);
}

TEST(Walk3d, TheSeabedAndTheSurfaceAreObstacles) {
  const ControllerParams p = params_3d();
  for (int trial = 0; trial < 50; ++trial) {
    ControllerState s;
    Rng rng(100 + trial);
    // Walk until a step heads down with some of it left, then put the seabed just below.
    int guard = 0;
    while (!(s.mode == Mode::kCollisionAvoidance && s.dir_z < -0.1 && s.wave.remaining_s > 0.0) &&
           ++guard < 100000)
      step(p, s, open_water(), kDt, rng);
    ASSERT_LT(guard, 100000);
    const uint64_t cut = s.counters.steps_cut_short;
    step(p, s, open_water(0.5, 5.0), kDt, rng);
    EXPECT_EQ(s.counters.steps_cut_short, cut + 1);
    EXPECT_EQ(s.counters.steps_cut_by_obstacle, s.counters.steps_cut_short - s.counters.steps_cut_by_field -
                                                    s.counters.steps_cut_by_pheromone -
                                                    s.counters.steps_cut_by_target);
    EXPECT_GE(s.dir_z, 0.0);  // the new step leaves the seabed
    // And the surface: a step heading up near it is cut, and the next goes down.
    guard = 0;
    while (!(s.mode == Mode::kCollisionAvoidance && s.dir_z > 0.1) && ++guard < 100000)
      step(p, s, open_water(), kDt, rng);
    step(p, s, open_water(5.0, 0.5), kDt, rng);
    EXPECT_LE(s.dir_z, 0.0);
  }
}

TEST(Walk3d, ApproachesATargetBelowAndClaimsIt) {
  const ControllerParams p = params_3d();
  ControllerState s;
  Rng rng(3);
  SensorFrame f = open_water();
  f.beacons.push_back({4, 1.2, 0.0, -1.0, false});  // ahead and below
  const MotionCommand c = step(p, s, f, kDt, rng);
  EXPECT_EQ(s.mode, Mode::kCatchingTarget);
  EXPECT_LT(c.vertical_mps, 0.0);
  EXPECT_FALSE(c.claim_target);
  f.beacons[0].range_m = 0.5;
  const MotionCommand claim = step(p, s, f, kDt, rng);
  ASSERT_TRUE(claim.claim_target);
  EXPECT_EQ(*claim.claim_target, 4);
}

TEST(Walk3d, ThePotentialFieldPushesAwayInThreeDimensions) {
  const ControllerParams p = params_3d(Strategy::kLevyApf);
  ControllerState s;
  Rng rng(3);
  SensorFrame f = open_water();
  f.neighbours.push_back({1, 0.5, 0.0, 1.2});  // a neighbour close above
  // The first turn (L = 0) ignores the field, as in 2D; then the field takes over.
  MotionCommand c = step(p, s, f, kDt, rng);
  for (int k = 0; k < 100 && s.mode == Mode::kTurning; ++k) c = step(p, s, f, kDt, rng);
  EXPECT_EQ(s.mode, Mode::kPotentialField);
  EXPECT_LT(c.vertical_mps, 0.0);
}

TEST(Walk3d, ThePlanarControllerNeverHeaves) {
  ControllerParams p = params_3d();
  p.three_d = false;
  ControllerState s;
  Rng rng(9);
  for (int k = 0; k < 5000; ++k) EXPECT_EQ(step(p, s, open_water(), kDt, rng).vertical_mps, 0.0);
}

// controller.survey_altitude_m: level walks and turns, the heave holding the altitude over what
// lies below, except while catching a target.
TEST(SurveyAltitude, WalksLevelAndHoldsTheAltitude) {
  ControllerParams p = params_3d(Strategy::kLevyApf);
  p.survey_altitude_m = 1.5;
  p.altitude_gain_per_s = 0.5;
  validate(p);
  ControllerState s;
  Rng rng(5);
  int walking = 0;
  for (int k = 0; k < 5000; ++k) {
    const double below = 1.5 + 0.4 * std::sin(0.01 * k);  // above and below the altitude
    const MotionCommand c = step(p, s, open_water(below, 5.0), kDt, rng);
    ASSERT_EQ(s.dir_z, 0.0);
    EXPECT_NEAR(c.vertical_mps, 0.5 * (1.5 - below), 1e-12) << "step " << k;
    if (s.mode == Mode::kCollisionAvoidance) {
      ++walking;
      EXPECT_NEAR(c.linear_mps, s.walk_speed_mps, 1e-12);
      EXPECT_EQ(s.walk_speed_mps, p.speed_mps);
    }
  }
  EXPECT_GT(walking, 1000);
  // Far above the altitude the heave is bounded; without an altimeter reading there is none.
  EXPECT_EQ(step(p, s, open_water(8.0, 1.5), kDt, rng).vertical_mps, -p.max_vertical_mps);
  SensorFrame blind = open_water();
  blind.clearance_below_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(step(p, s, blind, kDt, rng).vertical_mps, 0.0);
  // Catching a target dives to it whatever the altitude.
  SensorFrame f = open_water(1.5, 5.0);
  f.beacons.push_back({4, 1.2, 0.0, -1.0, false});
  const MotionCommand c = step(p, s, f, kDt, rng);
  EXPECT_EQ(s.mode, Mode::kCatchingTarget);
  EXPECT_LT(c.vertical_mps, 0.0);
}

TEST(SurveyAltitude, IsRefusedIn2dAndAtOrBelowTheDepthMargin) {
  ControllerParams p = params_3d();
  p.survey_altitude_m = 1.0;  // = depth_margin_m: the seabed would end every step
  EXPECT_THROW(validate(p), std::invalid_argument);
  p.survey_altitude_m = 1.2;
  EXPECT_NO_THROW(validate(p));
  p.three_d = false;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p.three_d = true;
  p.altitude_gain_per_s = 0.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace levyswarm::agents
