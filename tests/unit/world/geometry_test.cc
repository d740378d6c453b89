// Internal geometry (world/src/geometry.h) against independent formulas.
#include "geometry.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "levyswarm/agents/rng.h"

namespace levyswarm::world::internal {
namespace {

TEST(FastAtan2, AgreesWithTheStandardLibrary) {
  Rng rng(7);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double scale = std::pow(10.0, rng.uniform(-6, 6));
    const double y = rng.uniform(-1, 1) * scale;
    const double x = rng.uniform(-1, 1) * scale;
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 2e-15);
  EXPECT_DOUBLE_EQ(fast_atan2(0, -1), std::numbers::pi);
  EXPECT_DOUBLE_EQ(fast_atan2(1, 0), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(fast_atan2(-1, 0), -std::numbers::pi / 2);
  EXPECT_EQ(fast_atan2(0, 1), 0.0);
}

TEST(BodyBearings, AreBitIdenticalToTheScalarExpression) {
  Rng rng(11);
  for (int n = 0; n <= 37; ++n) {
    std::vector<double> dx(n), dy(n), out(n);
    for (int k = 0; k < n; ++k) {
      const double scale = std::pow(10.0, rng.uniform(-8, 8));
      dx[k] = k % 7 == 3 ? 0.0 : rng.uniform(-1, 1) * scale;
      dy[k] = k % 5 == 2 ? 0.0 : rng.uniform(-1, 1) * scale;
    }
    const double yaw = rng.uniform(-4, 4);
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    body_bearings(c, s, dx.data(), dy.data(), out.data(), n);
    for (int k = 0; k < n; ++k) {
      const double expected = fast_atan2(c * dy[k] - s * dx[k], c * dx[k] + s * dy[k]);
      EXPECT_EQ(std::bit_cast<uint64_t>(out[k]), std::bit_cast<uint64_t>(expected))
          << "n " << n << " k " << k;
    }
  }
}

TEST(WrapAngle, MapsIntoMinusPiPi) {
  constexpr double kPi = std::numbers::pi;
  for (double a : {-7.0, -kPi, -1.0, 0.0, kPi, 4.0, 12.0, 100.0}) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, 2 * kPi), 0.0, 1e-12);
  }
}

TEST(RayCast, HitsARotatedBoxAtTheRightDistance) {
  Obstacle o;
  o.kind = ShapeKind::kBox;
  o.x_m = 2;
  o.y_m = 0;
  o.half_x_m = 0.5;
  o.half_y_m = 0.5;
  o.yaw_rad = std::numbers::pi / 4;  // a diamond whose left corner is at x = 2 - 0.707
  const StaticShape s = make_static_shape(o);
  EXPECT_NEAR(ray_cast(s, 0, 0, 1, 0), 2 - std::sqrt(0.5), 1e-12);
  EXPECT_EQ(ray_cast(s, 0, 0, -1, 0), kInf);
  EXPECT_EQ(ray_cast(s, 0, 2, 1, 0), kInf);
  EXPECT_EQ(ray_cast(s, 2, 0, 1, 0), 0.0);  // from inside
}

TEST(CircleContact, PushesOutOfBoxesAndCylinders) {
  Obstacle box;
  box.kind = ShapeKind::kBox;
  box.half_x_m = 1;
  box.half_y_m = 1;
  Contact c;
  ASSERT_TRUE(circle_contact(make_static_shape(box), 1.1, 0, 0.15, c));
  EXPECT_NEAR(c.depth, 0.05, 1e-12);
  EXPECT_NEAR(c.nx, 1, 1e-12);
  EXPECT_FALSE(circle_contact(make_static_shape(box), 1.2, 0, 0.15, c));
  ASSERT_TRUE(circle_contact(make_static_shape(box), 0.1, 0.9, 0.15, c));  // centre inside
  EXPECT_NEAR(c.depth, 0.25, 1e-12);
  EXPECT_NEAR(c.ny, 1, 1e-12);
  Obstacle pole;
  pole.kind = ShapeKind::kCylinder;
  pole.radius_m = 0.5;
  ASSERT_TRUE(circle_contact(make_static_shape(pole), 0, -0.6, 0.15, c));
  EXPECT_NEAR(c.depth, 0.05, 1e-12);
  EXPECT_NEAR(c.ny, -1, 1e-12);
}

}  // namespace
}  // namespace levyswarm::world::internal
