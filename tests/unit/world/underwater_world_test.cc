// The underwater world behind WorldState: scenario, step, sensors (issue 6, items 1-3).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "levyswarm/agents/rng.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world {
namespace {

ScenarioConfig wet_config() {
  ScenarioConfig c;
  c.robot_count = 10;
  c.target_count = 6;
  c.obstacles.count = 8;
  c.underwater.enabled = true;
  c.ir.max_range_m = 2.0;
  c.targets.sensing_range_m = 1.5;
  return c;
}

TEST(UnderwaterScenario, KeepsThePlanarLayoutAndAddsDepths) {
  ScenarioConfig c = wet_config();
  c.underwater.enabled = false;
  const Scenario flat = build_scenario(c, 3);
  c.underwater.enabled = true;
  const Scenario wet = build_scenario(c, 3);
  const auto& u = c.underwater;
  ASSERT_EQ(flat.obstacles.size(), wet.obstacles.size());
  for (size_t i = 0; i < wet.obstacles.size(); ++i) {
    EXPECT_EQ(flat.obstacles[i].x_m, wet.obstacles[i].x_m);
    EXPECT_EQ(flat.obstacles[i].y_m, wet.obstacles[i].y_m);
    EXPECT_EQ(flat.obstacles[i].height_m, 0.0);
    EXPECT_GE(wet.obstacles[i].height_m, u.min_rock_height_m);
    EXPECT_LE(wet.obstacles[i].height_m, u.max_rock_height_m);
  }
  ASSERT_EQ(flat.targets.size(), wet.targets.size());
  for (size_t i = 0; i < wet.targets.size(); ++i) {
    EXPECT_EQ(flat.targets[i].x_m, wet.targets[i].x_m);
    EXPECT_GE(wet.targets[i].z_m, -u.depth_m + u.min_target_height_m);
    EXPECT_LE(wet.targets[i].z_m, -u.depth_m + u.max_target_height_m);
  }
  for (size_t i = 0; i < wet.robot_starts.size(); ++i) {
    EXPECT_EQ(flat.robot_starts[i].x_m, wet.robot_starts[i].x_m);
    EXPECT_EQ(flat.robot_starts[i].yaw_rad, wet.robot_starts[i].yaw_rad);
    EXPECT_LE(wet.robot_starts[i].z_m, -u.min_start_depth_m);
    EXPECT_GE(wet.robot_starts[i].z_m, -u.max_start_depth_m);
  }
}

TEST(WorldState, TheEngineIsTheScenariosChoiceMadeOnceByInitState) {
  ScenarioConfig c = wet_config();
  for (bool wet : {false, true}) {
    c.underwater.enabled = wet;
    const Scenario sc = build_scenario(c, 3);
    WorldState state = init_state(sc);
    ASSERT_TRUE(state.initialised());
    EXPECT_EQ(state.underwater(), wet);
    const std::vector<BodyCommand> go(sc.robot_starts.size(), {0.3, 0.2, wet ? -0.1 : 0.0, false});
    for (int k = 0; k < 50; ++k) step(sc, state, go);
    // The same bodies with no engine hash as the bodies alone: the planar engine adds nothing to
    // them, the underwater one its Bullet world.
    WorldState bodies_only;
    bodies_only.bodies = state.bodies;
    bodies_only.step = state.step;
    bodies_only.time_s = state.time_s;
    EXPECT_EQ(state_hash(state) == state_hash(bodies_only), !wet) << "wet " << wet;
    // Sensing goes to the same engine: only the underwater one measures clearances.
    std::vector<SensorFrame> r;
    sense_all(sc, state, make_beacons(sc), r);
    ASSERT_EQ(r.size(), sc.robot_starts.size());
    EXPECT_EQ(r[0].clearance_above_m < 1e9, wet) << "wet " << wet;
  }
}

TEST(UnderwaterScenario, RejectsABodyLargerThanThePlacementRadius) {
  ScenarioConfig c = wet_config();
  c.underwater.vehicle = bluerov2_heavy();  // 0.46 x 0.58 m: half-diagonal 0.37 m
  EXPECT_THROW(build_scenario(c, 1), std::invalid_argument);
  c.robot.radius_m = 0.4;
  c.obstacles.clearance_m = 0.8;
  EXPECT_NO_THROW(build_scenario(c, 1));
  c.underwater.depth_m = -1.0;
  EXPECT_THROW(build_scenario(c, 1), std::invalid_argument);
}

Scenario two_robots(double dz, double dropout = 0.0) {
  ScenarioConfig c = wet_config();
  c.robot_count = 2;
  c.target_count = 1;
  c.obstacles.count = 0;
  c.underwater.ranging.dropout_probability = dropout;
  c.underwater.ranging.range_noise_stddev_m = 0.0;
  c.underwater.ranging.bearing_noise_stddev_rad = 0.0;
  c.underwater.ranging.elevation_noise_stddev_rad = 0.0;
  c.underwater.target_detection_probability = 1.0;
  c.explicit_robots = {{5.0, 5.0, 0.0, -5.0}, {6.0, 5.0, 0.0, -5.0 + dz}};
  c.explicit_targets = {{5.0, 5.0, -6.0}};
  return build_scenario(c, 2);
}

TEST(UnderwaterSensors, RangeBearingElevationAndClearances) {
  const Scenario sc = two_robots(1.0);
  const WorldState state = init_state(sc);
  const BeaconSet beacons = make_beacons(sc);
  SensorFrame r;
  sense(sc, state, beacons, 0, r);
  ASSERT_EQ(r.neighbours.size(), 1u);
  EXPECT_EQ(r.neighbours[0].id, 1);
  EXPECT_NEAR(r.neighbours[0].range_m, std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(r.neighbours[0].bearing_rad, 0.0, 1e-5);
  EXPECT_NEAR(r.neighbours[0].elevation_rad, std::numbers::pi / 4, 1e-5);
  // The target 1 m straight below, detected for sure.
  ASSERT_EQ(r.beacons.size(), 1u);
  EXPECT_NEAR(r.beacons[0].range_m, 1.0, 1e-5);
  EXPECT_NEAR(r.beacons[0].elevation_rad, -std::numbers::pi / 2, 1e-5);
  const double half = 0.5 * sc.config.underwater.vehicle.width_m;
  EXPECT_NEAR(r.clearance_below_m, 5.0 - half, 1e-4);
  EXPECT_NEAR(r.clearance_above_m, 5.0 - half, 1e-4);
  // Walls 5 m away, beyond the sonar: every beam reads its maximum.
  for (double d : r.ir_ranges_m) EXPECT_DOUBLE_EQ(d, sc.config.ir.max_range_m);
}

TEST(UnderwaterSensors, RangingDropsOutAtItsRateAndHoldsBetweenUpdates) {
  const Scenario sc = two_robots(0.5, 0.3);
  WorldState state = init_state(sc);
  const BeaconSet beacons = make_beacons(sc);
  const uint64_t period = static_cast<uint64_t>(
      std::llround(sc.config.underwater.ranging.update_period_s / sc.config.dt_s));
  ASSERT_GT(period, 1u);
  int updates = 0, heard = 0;
  SensorFrame r, previous;
  std::vector<BodyCommand> idle(2);
  for (int k = 0; k < 4000; ++k) {
    sense(sc, state, beacons, 0, r);
    if (state.step % period != 0 && state.step > 0) {
      // Between updates: the same readings as at the last update.
      ASSERT_EQ(r.neighbours.size(), previous.neighbours.size());
      if (!r.neighbours.empty()) {
        EXPECT_EQ(r.neighbours[0].range_m, previous.neighbours[0].range_m);
      }
    } else {
      ++updates;
      heard += r.neighbours.empty() ? 0 : 1;
    }
    previous = r;
    step(sc, state, idle);
  }
  const double rate = 1.0 - static_cast<double>(heard) / updates;
  EXPECT_NEAR(rate, 0.3, 4.0 * std::sqrt(0.3 * 0.7 / updates)) << updates << " updates";
}

TEST(UnderwaterSensors, TargetsAreDetectedWithTheirProbability) {
  ScenarioConfig c = wet_config();
  c.robot_count = 1;
  c.target_count = 1;
  c.obstacles.count = 0;
  c.underwater.target_detection_probability = 0.6;
  c.explicit_robots = {{5.0, 5.0, 0.0, -5.0}};
  c.explicit_targets = {{5.5, 5.0, -5.5}};
  const Scenario sc = build_scenario(c, 4);
  WorldState state = init_state(sc);
  const BeaconSet beacons = make_beacons(sc);
  int seen = 0;
  const int n = 3000;
  SensorFrame r;
  std::vector<BodyCommand> idle(1);
  for (int k = 0; k < n; ++k) {
    sense(sc, state, beacons, 0, r);
    seen += static_cast<int>(r.beacons.size());
    step(sc, state, idle);
  }
  EXPECT_NEAR(static_cast<double>(seen) / n, 0.6, 4.0 * std::sqrt(0.24 / n));
}

uint64_t run(uint64_t seed, int steps) {
  const Scenario sc = build_scenario(wet_config(), seed);
  WorldState state = init_state(sc);
  Rng rng = Rng::for_stream(seed, "test/commands");
  std::vector<BodyCommand> cmds(sc.robot_starts.size());
  for (int k = 0; k < steps; ++k) {
    for (auto& c : cmds) c = {rng.uniform(0.0, 0.6), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3), false};
    step(sc, state, cmds);
  }
  return state_hash(state);
}

TEST(UnderwaterWorld, GoldenDeterminism) {
  const uint64_t a = run(9, 600);
  EXPECT_EQ(a, run(9, 600));
  EXPECT_NE(a, run(10, 600));
}

TEST(UnderwaterWorld, BodiesStopAtTheSeabedAndBadCommandsAreCounted) {
  const Scenario sc = build_scenario(wet_config(), 5);
  WorldState state = init_state(sc);
  std::vector<BodyCommand> down(sc.robot_starts.size(), BodyCommand{0.0, 0.0, -0.5, false});
  down[0].vertical_mps = std::nan("");
  for (int k = 0; k < 1500; ++k) step(sc, state, down);  // 48 s: 0.5 m/s would go 24 m
  EXPECT_EQ(state.counters.rejected_commands, 1500u);
  const double half = 0.5 * sc.config.underwater.vehicle.width_m;
  for (size_t i = 1; i < state.bodies.size(); ++i) {
    EXPECT_GT(state.bodies[i].z_m, -sc.config.underwater.depth_m + half - 0.05) << i;
    EXPECT_LT(state.bodies[i].z_m, -sc.config.underwater.depth_m + 3.2) << i;  // on a rock at most
  }
  EXPECT_LT(max_penetration_m(sc, state), 0.05);
  EXPECT_THROW(WorldState copy(state), std::logic_error);
}

}  // namespace
}  // namespace levyswarm::world
