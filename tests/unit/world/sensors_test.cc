#include "levyswarm/world/sensors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "crafted_scenario.h"
#include "levyswarm/agents/rng.h"

namespace levyswarm::world {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-9;

using levyswarm::testing::crafted;

SensorFrame read(const Scenario& sc, const WorldState& state, int i,
                    const BeaconSet& beacons = BeaconSet()) {
  std::vector<SensorFrame> all;
  sense_all(sc, state, beacons, all);
  return all.at(i);
}

TEST(IrSensors, FacingAWallReadsTheDistanceFromTheSurface) {
  // Wall surface at x = 20; centre 0.3 m away: the front sensor reads 0.3 - 0.15.
  const Scenario sc = build_scenario(crafted({{19.7, 10, 0}}), 1);
  const SensorFrame r = read(sc, init_state(sc), 0);
  ASSERT_EQ(r.ir_ranges_m.size(), 6u);
  EXPECT_NEAR(r.ir_ranges_m[0], 0.15, kTol);
  // 60 deg sensors: mount at (19.7 + 0.075, 10 +- 0.13), best ray at 60 - 14.3 deg.
  const double ox = 19.7 + 0.15 * std::cos(kPi / 3);
  const double expected = (20 - ox) / std::cos(kPi / 3 - 0.25);
  EXPECT_NEAR(r.ir_ranges_m[1], expected, kTol);
  EXPECT_NEAR(r.ir_ranges_m[5], expected, kTol);
  for (int k : {2, 3, 4}) EXPECT_EQ(r.ir_ranges_m[k], 0.4) << "sensor " << k;
}

TEST(IrSensors, NothingIsSeenBeyondMaxRange) {
  const Scenario sc = build_scenario(crafted({{19.4, 10, 0}}), 1);  // 0.45 m from the surface
  const SensorFrame r = read(sc, init_state(sc), 0);
  for (double range : r.ir_ranges_m) EXPECT_EQ(range, 0.4);
}

TEST(IrSensors, AnObstacleOnTheLeftIsSeenBy60And120DegreeSensors) {
  Obstacle wall;  // a long box whose lower face is at y = 10.4
  wall.kind = ShapeKind::kBox;
  wall.x_m = 10;
  wall.y_m = 10.5;
  wall.half_x_m = 2;
  wall.half_y_m = 0.1;
  const Scenario sc = build_scenario(crafted({{10, 10, 0}}, {wall}), 1);
  const SensorFrame r = read(sc, init_state(sc), 0);
  const double oy = 10 + 0.15 * std::sin(kPi / 3);
  const double expected = (10.4 - oy) / std::sin(kPi / 3 + 0.25);
  EXPECT_NEAR(r.ir_ranges_m[1], expected, kTol);
  EXPECT_NEAR(r.ir_ranges_m[2], expected, kTol);
  for (int k : {0, 3, 4, 5}) EXPECT_EQ(r.ir_ranges_m[k], 0.4) << "sensor " << k;
}

TEST(IrSensors, SeeCylindersAndOtherRobotsButNotTargets) {
  Obstacle pole;
  pole.kind = ShapeKind::kCylinder;
  pole.x_m = 10;
  pole.y_m = 9.5;  // straight behind a robot facing +y... placed at -y of the robot
  pole.radius_m = 0.2;
  const Scenario sc = build_scenario(
      crafted({{10, 10, kPi / 2}, {10, 10.5, 0}}, {pole}, {{11, 10, 0}}), 1);
  const SensorFrame r = read(sc, init_state(sc), 0);
  EXPECT_NEAR(r.ir_ranges_m[0], 0.5 - 0.3, kTol);        // the robot ahead
  EXPECT_NEAR(r.ir_ranges_m[3], 0.5 - 0.2 - 0.15, kTol); // the pole behind
  EXPECT_EQ(r.ir_ranges_m[5], 0.4);                      // the target on the right is no body
}

// Distance along a ray to a circle, or infinity: written apart from world/src.
double ray_to_circle(double ox, double oy, double dx, double dy, double cx, double cy, double r) {
  const double mx = ox - cx;
  const double my = oy - cy;
  if (mx * mx + my * my <= r * r) return 0.0;
  const double b = mx * dx + my * dy;
  const double disc = b * b - (mx * mx + my * my - r * r);
  if (b >= 0.0 || disc < 0.0) return std::numeric_limits<double>::infinity();
  return -b - std::sqrt(disc);
}

TEST(IrSensors, ReadOtherRobotsAsABruteForceRayCastDoes) {
  // A crowd in the middle of an empty arena (no wall within IR reach): every reading is the
  // nearest hit of any ray of the sensor on any other robot, capped at max_range.
  for (double radius : {0.15, 0.037}) {
    Rng rng = Rng::for_stream(5, "test/crowd");
    std::vector<Pose2> robots;
    while (robots.size() < 250) {
      const Pose2 p{rng.uniform(7, 13), rng.uniform(7, 13), rng.uniform(-kPi, kPi)};
      bool clear = true;
      for (const auto& q : robots) clear &= std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) > 2 * radius;
      if (clear) robots.push_back(p);
    }
    ScenarioConfig c = crafted(robots);
    c.robot.radius_m = radius;
    c.robot.wheel_base_m = 1.5 * radius;
    c.obstacles.clearance_m = 2 * radius;
    const Scenario sc = build_scenario(c, 1);
    std::vector<SensorFrame> all;
    sense_all(sc, init_state(sc), BeaconSet(), all);
    const auto& ir = c.ir;
    int hits = 0;
    for (size_t i = 0; i < robots.size(); ++i) {
      const Pose2& me = robots[i];
      for (size_t k = 0; k < ir.angles_rad.size(); ++k) {
        const double mount = me.yaw_rad + ir.angles_rad[k];
        const double ox = me.x_m + radius * std::cos(mount);
        const double oy = me.y_m + radius * std::sin(mount);
        double expected = ir.max_range_m;
        for (int q = 0; q < ir.rays_per_sensor; ++q) {
          const double a = mount + ir.aperture_rad * (q / (ir.rays_per_sensor - 1.0) - 0.5);
          for (size_t j = 0; j < robots.size(); ++j) {
            if (j == i) continue;
            expected = std::min(expected, ray_to_circle(ox, oy, std::cos(a), std::sin(a),
                                                        robots[j].x_m, robots[j].y_m, radius));
          }
        }
        hits += expected < ir.max_range_m;
        EXPECT_NEAR(all[i].ir_ranges_m[k], expected, kTol) << "robot " << i << " sensor " << k;
      }
    }
    EXPECT_GT(hits, 100) << "radius " << radius;  // the crowd is dense enough to test
  }
}

TEST(NeighbourSensor, ReportsExactRangeAndBearingWithinRange) {
  const Scenario sc = build_scenario(
      crafted({{5, 5, kPi / 2}, {6, 5, 0}, {5, 6.4, 0}, {5, 3.4, 0}, {4, 4, 0}}), 1);
  SensorFrame r = read(sc, init_state(sc), 0);
  std::sort(r.neighbours.begin(), r.neighbours.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  ASSERT_EQ(r.neighbours.size(), 3u);
  EXPECT_EQ(r.neighbours[0].id, 1);
  EXPECT_NEAR(r.neighbours[0].range_m, 1.0, kTol);
  EXPECT_NEAR(r.neighbours[0].bearing_rad, -kPi / 2, kTol);
  EXPECT_EQ(r.neighbours[1].id, 2);
  EXPECT_NEAR(r.neighbours[1].range_m, 1.4, kTol);
  EXPECT_NEAR(r.neighbours[1].bearing_rad, 0.0, kTol);
  EXPECT_EQ(r.neighbours[2].id, 4);  // 3 is 1.6 m away, beyond 1.5
  EXPECT_NEAR(r.neighbours[2].range_m, std::sqrt(2.0), kTol);
  EXPECT_NEAR(r.neighbours[2].bearing_rad, 3 * kPi / 4, kTol);
}

TEST(TargetSensor, UnfoundTargetsOnlyWithinSensingRangePheromoneOnlyOnceFound) {
  // Targets 0.9, 1.2, 2.9 and 3.5 m ahead of robot 0.
  const Scenario sc = build_scenario(
      crafted({{5, 5, 0}, {8.4, 8, 0}}, {}, {{5.9, 5, 0}, {6.2, 5, 0}, {7.9, 5, 0}, {8.5, 5, 0}}),
      1);
  const WorldState state = init_state(sc);
  BeaconSet beacons = make_beacons(sc);
  SensorFrame r = read(sc, state, 0, beacons);
  ASSERT_EQ(r.beacons.size(), 1u);
  EXPECT_EQ(r.beacons[0].target_id, 0);
  EXPECT_FALSE(r.beacons[0].repelling);
  EXPECT_NEAR(r.beacons[0].range_m, 0.9, kTol);
  EXPECT_NEAR(r.beacons[0].bearing_rad, 0.0, kTol);

  // Robot 1 finds targets 1, 2 and 3 (it stands within 1 m of none of them, so move the claim).
  for (int t : {1, 2, 3}) {
    ASSERT_EQ(beacons.claim(1, t, sc.targets[t].x_m, sc.targets[t].y_m + 0.5, 0.0, 1, 0.032, 1.0),
              ClaimResult::kAccepted);
  }
  r = read(sc, state, 0, beacons);
  ASSERT_EQ(r.beacons.size(), 3u);
  EXPECT_EQ(r.beacons[0].target_id, 0);
  EXPECT_FALSE(r.beacons[0].repelling);
  EXPECT_EQ(r.beacons[1].target_id, 1);
  EXPECT_TRUE(r.beacons[1].repelling);
  EXPECT_NEAR(r.beacons[1].range_m, 1.2, kTol);
  EXPECT_EQ(r.beacons[2].target_id, 2);
  EXPECT_TRUE(r.beacons[2].repelling);  // 2.9 m < 3 m; target 3 at 3.5 m is not heard
}

ScenarioConfig noisy_crowd() {
  ScenarioConfig c;
  c.robot_count = 200;
  c.ir.noise_stddev_m = 0.01;
  c.neighbours.range_noise_stddev_m = 0.02;
  c.neighbours.bearing_noise_stddev_rad = 0.05;
  return c;
}

bool equal(const std::vector<SensorFrame>& a, const std::vector<SensorFrame>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].ir_ranges_m != b[i].ir_ranges_m || a[i].neighbours.size() != b[i].neighbours.size() ||
        a[i].beacons.size() != b[i].beacons.size()) {
      return false;
    }
    for (size_t k = 0; k < a[i].neighbours.size(); ++k) {
      const auto& p = a[i].neighbours[k];
      const auto& q = b[i].neighbours[k];
      if (p.id != q.id || p.range_m != q.range_m || p.bearing_rad != q.bearing_rad) return false;
    }
    for (size_t k = 0; k < a[i].beacons.size(); ++k) {
      const auto& p = a[i].beacons[k];
      const auto& q = b[i].beacons[k];
      if (p.target_id != q.target_id || p.range_m != q.range_m ||
          p.bearing_rad != q.bearing_rad || p.repelling != q.repelling) {
        return false;
      }
    }
  }
  return true;
}

TEST(SenseAll, DoesNotDependOnThreadCountOrOrder) {
  const Scenario sc = build_scenario(noisy_crowd(), 4);
  WorldState state = init_state(sc);
  Rng rng = Rng::for_stream(4, "test/commands");
  std::vector<BodyCommand> commands(200);
  for (int k = 0; k < 200; ++k) {
    for (auto& c : commands) c = {0.6, rng.uniform(-2, 2), 0, false};
    step(sc, state, commands);
  }
  const BeaconSet beacons = make_beacons(sc);
  std::vector<SensorFrame> one, two, three;
  sense_all(sc, state, beacons, one, 1);
  sense_all(sc, state, beacons, two, 2);
  sense_all(sc, state, beacons, three, 3);
  EXPECT_TRUE(equal(one, two));
  EXPECT_TRUE(equal(one, three));
  // One robot at a time, in reverse order, gives the same readings.
  std::vector<SensorFrame> single(200);
  for (int i = 199; i >= 0; --i) sense(sc, state, beacons, i, single[i]);
  EXPECT_TRUE(equal(one, single));
  // A copy of the state (a rebuilt broadphase) reads the same.
  const WorldState copy = state;
  std::vector<SensorFrame> from_copy;
  sense_all(sc, copy, beacons, from_copy, 2);
  EXPECT_TRUE(equal(one, from_copy));
}

TEST(SenseAll, NoiseComesFromTheSeededStreamAndChangesEachStep) {
  ScenarioConfig quiet = noisy_crowd();
  quiet.ir.noise_stddev_m = 0;
  quiet.neighbours.range_noise_stddev_m = 0;
  quiet.neighbours.bearing_noise_stddev_rad = 0;
  const Scenario noisy_sc = build_scenario(noisy_crowd(), 4);
  const Scenario quiet_sc = build_scenario(quiet, 4);
  WorldState state = init_state(noisy_sc);
  const BeaconSet beacons = make_beacons(noisy_sc);
  std::vector<SensorFrame> noisy, clean, again;
  sense_all(noisy_sc, state, beacons, noisy);
  sense_all(quiet_sc, state, beacons, clean);
  sense_all(noisy_sc, state, beacons, again);
  EXPECT_TRUE(equal(noisy, again));
  EXPECT_FALSE(equal(noisy, clean));
  step(noisy_sc, state, {});  // nobody moves; only the step changes
  std::vector<SensorFrame> next;
  sense_all(noisy_sc, state, beacons, next);
  EXPECT_FALSE(equal(noisy, next));
  for (const auto& r : noisy) {
    for (double range : r.ir_ranges_m) {
      EXPECT_GE(range, 0.0);
      EXPECT_LE(range, noisy_sc.config.ir.max_range_m);
    }
  }
}

}  // namespace
}  // namespace levyswarm::world
