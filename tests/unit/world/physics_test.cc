#include "levyswarm/world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "levyswarm/agents/rng.h"

namespace levyswarm::world {
namespace {

// Random-walk commands from a seeded stream: speeds beyond the limits on purpose.
std::vector<BodyCommand> random_commands(Rng& rng, size_t n) {
  std::vector<BodyCommand> out(n);
  for (auto& c : out) {
    c.linear_mps = rng.uniform(-0.3, 1.0);
    c.angular_radps = rng.uniform(-4.0, 4.0);
    c.held = rng.uniform01() < 0.05;
  }
  return out;
}

uint64_t run_trial(uint64_t seed, int steps) {
  ScenarioConfig c;
  c.robot_count = 6;
  const Scenario sc = build_scenario(c, seed);
  WorldState state = init_state(sc);
  Rng rng = Rng::for_stream(seed, "test/commands");
  for (int k = 0; k < steps; ++k) step(sc, state, random_commands(rng, sc.robot_starts.size()));
  return state_hash(state);
}

TEST(Step, GoldenDeterminism) {
  const uint64_t first = run_trial(42, 2000);
  EXPECT_EQ(first, run_trial(42, 2000));
  EXPECT_NE(first, run_trial(43, 2000));
}

TEST(Step, ACopiedStateContinuesIdentically) {
  ScenarioConfig c;
  c.robot_count = 30;
  const Scenario sc = build_scenario(c, 3);
  WorldState a = init_state(sc);
  Rng rng = Rng::for_stream(3, "test/commands");
  for (int k = 0; k < 300; ++k) step(sc, a, random_commands(rng, 30));
  WorldState b = a;  // a fresh broadphase, built from the poses
  Rng rng_b = rng;
  for (int k = 0; k < 700; ++k) {
    step(sc, a, random_commands(rng, 30));
    step(sc, b, random_commands(rng_b, 30));
  }
  EXPECT_EQ(state_hash(a), state_hash(b));
  EXPECT_EQ(a.step, 1000u);
}

TEST(Step, NothingOverlapsOverALongCrowdedRun) {
  ScenarioConfig c;
  c.obstacles.count = 60;
  c.robot_count = 150;
  const Scenario sc = build_scenario(c, 11);
  WorldState state = init_state(sc);
  Rng rng = Rng::for_stream(11, "test/commands");
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    step(sc, state, random_commands(rng, sc.robot_starts.size()));
    if (k % 5 == 0) worst = std::max(worst, max_penetration_m(sc, state));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(state.counters.robot_contacts, 100u);
  EXPECT_GT(state.counters.static_contacts, 100u);
  for (const auto& b : state.bodies) {
    EXPECT_GE(b.x_m, c.robot.radius_m - 1e-3);
    EXPECT_LE(b.x_m, c.arena.width_m - c.robot.radius_m + 1e-3);
    EXPECT_GE(b.y_m, c.robot.radius_m - 1e-3);
    EXPECT_LE(b.y_m, c.arena.height_m - c.robot.radius_m + 1e-3);
  }
}

ScenarioConfig empty_arena(std::vector<Pose2> robots) {
  ScenarioConfig c;
  c.obstacles.count = 0;
  c.target_count = 0;
  c.robot_count = static_cast<int>(robots.size());
  c.explicit_robots = std::move(robots);
  return c;
}

TEST(Step, DrivesStraightAtTheCommandedSpeed) {
  const Scenario sc = build_scenario(empty_arena({{5, 5, 0}}), 1);
  WorldState state = init_state(sc);
  const BodyCommand forward{0.5, 0.0, 0.0, false};
  for (int k = 0; k < 100; ++k) step(sc, state, std::span(&forward, 1));
  EXPECT_NEAR(state.bodies[0].x_m, 5 + 0.5 * 100 * sc.config.dt_s, 1e-9);
  EXPECT_DOUBLE_EQ(state.bodies[0].y_m, 5);
  EXPECT_NEAR(state.time_s, 3.2, 1e-12);
}

TEST(Step, AppliesDifferentialDriveWheelLimits) {
  const Scenario sc = build_scenario(empty_arena({{5, 5, 0}}), 1);
  WorldState state = init_state(sc);
  BodyCommand c{10.0, 0.0, 0.0, false};
  step(sc, state, std::span(&c, 1));
  EXPECT_DOUBLE_EQ(state.bodies[0].linear_mps, 0.6);
  c = {0.0, 10.0, 0.0, false};
  step(sc, state, std::span(&c, 1));
  EXPECT_DOUBLE_EQ(state.bodies[0].angular_radps, 3.0);
  // v_l = 0.6 - 3 * 0.125 = 0.225, v_r = 0.975 -> 0.6: v = 0.4125, omega = 1.5.
  c = {0.6, 3.0, 0.0, false};
  step(sc, state, std::span(&c, 1));
  EXPECT_DOUBLE_EQ(state.bodies[0].linear_mps, 0.4125);
  EXPECT_DOUBLE_EQ(state.bodies[0].angular_radps, 1.5);
}

TEST(Step, HeldMissingAndNonFiniteCommandsStandStill) {
  const Scenario sc = build_scenario(empty_arena({{5, 5, 0}, {8, 8, 0}, {12, 12, 1}}), 1);
  WorldState state = init_state(sc);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BodyCommand> commands = {{0.5, 0, 0, true}, {nan, 0, 0, false}};
  for (int k = 0; k < 10; ++k) step(sc, state, commands);
  EXPECT_EQ(state.bodies[0].x_m, 5);
  EXPECT_EQ(state.bodies[1].x_m, 8);
  EXPECT_EQ(state.bodies[2].x_m, 12);
  EXPECT_EQ(state.counters.rejected_commands, 10u);
}

TEST(Step, StopsAtAWall) {
  const Scenario sc = build_scenario(empty_arena({{19, 10, 0}}), 1);
  WorldState state = init_state(sc);
  const BodyCommand forward{0.6, 0.0, 0.0, false};
  for (int k = 0; k < 200; ++k) step(sc, state, std::span(&forward, 1));
  EXPECT_NEAR(state.bodies[0].x_m, 20 - 0.15, 1e-6);
}

TEST(Step, HeadOnRobotsDoNotPassThroughEachOther) {
  const Scenario sc = build_scenario(empty_arena({{9, 10, 0}, {11, 10, 3.141592653589793}}), 1);
  WorldState state = init_state(sc);
  const std::vector<BodyCommand> commands = {{0.6, 0, 0, false}, {0.6, 0, 0, false}};
  for (int k = 0; k < 300; ++k) step(sc, state, commands);
  EXPECT_LT(state.bodies[0].x_m, state.bodies[1].x_m);
  EXPECT_NEAR(state.bodies[1].x_m - state.bodies[0].x_m, 0.3, 1e-3);
  EXPECT_GT(state.counters.robot_contacts, 0u);
}

TEST(Step, ADrivenRobotPushesAStoppedOne) {
  const Scenario sc = build_scenario(empty_arena({{9, 10, 0}, {9.4, 10, 0}}), 1);
  WorldState state = init_state(sc);
  const std::vector<BodyCommand> commands = {{0.6, 0, 0, false}, {0, 0, 0, true}};
  for (int k = 0; k < 100; ++k) step(sc, state, commands);
  EXPECT_GT(state.bodies[1].x_m, 9.5);
  EXPECT_LT(max_penetration_m(sc, state), 1e-3);
}

}  // namespace
}  // namespace levyswarm::world
