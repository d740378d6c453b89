// One state machine, two geometries: the plane's and the underwater volume's rules applied in
// Fig. 4's one order of checks, the geometry chosen once when a Controller is built.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "levyswarm/agents/controller.h"

namespace levyswarm::agents {
namespace {

constexpr double kDt = 0.128;

ControllerParams params(bool three_d) {
  ControllerParams p = preset(Strategy::kLevyApf);
  p.three_d = three_d;
  return p;
}

// Walking the middle of a level step, in open water or on an open floor.
ControllerState walking() {
  ControllerState s;
  s.started = true;
  s.mode = Mode::kCollisionAvoidance;
  start_walk(s.wave, 3.0, 0.6);
  s.walk_speed_mps = 0.6;
  return s;
}

SensorFrame open(double target_range_m) {
  SensorFrame f;
  f.ir_max_range_m = 0.4;
  f.ir_ranges_m.assign(kJasmineIrCount, 0.4);
  f.clearance_below_m = 5.0;
  f.clearance_above_m = 5.0;
  f.beacons.push_back({3, target_range_m, 0.0, 0.0, false});
  return f;
}

TEST(ControllerGeometry, InBothACatchWithinRangeIsCheckedBeforeTheObstacleAhead) {
  for (bool three_d : {false, true}) {
    const Controller dut(params(three_d));
    ControllerState s = walking();
    Rng rng(1);
    SensorFrame f = open(0.3);  // within catch_range_m
    f.ir_ranges_m[0] = 0.05;    // and a wall dead ahead
    f.clearance_below_m = 0.2;  // and (3D) the seabed just below
    const MotionCommand c = dut.step(s, f, kDt, rng);
    ASSERT_TRUE(c.claim_target) << "three_d " << three_d;
    EXPECT_EQ(*c.claim_target, 3);
    EXPECT_EQ(s.mode, Mode::kCatchingTarget);
    // The approach ends the walk (a cut, by the target); the wall is never looked at.
    EXPECT_EQ(s.counters.steps_cut_by_target, 1u);
    EXPECT_EQ(s.counters.steps_cut_by_obstacle, 0u);
    EXPECT_EQ(s.counters.steps_cut_short, 1u);
    EXPECT_EQ(s.counters.turns, 0u);
    EXPECT_EQ(c.linear_mps, 0.0);
    EXPECT_EQ(c.vertical_mps, 0.0);
  }
}

TEST(ControllerGeometry, OnlyThePlanarApproachGivesWayToAnObstacle) {
  ControllerState s2 = walking();
  ControllerState s3 = s2;  // the same state, stepped by each geometry
  Rng rng2(1), rng3(1);
  SensorFrame f = open(0.8);  // beyond catch_range_m
  f.ir_ranges_m[0] = 0.05;
  const MotionCommand c2 = Controller(params(false)).step(s2, f, kDt, rng2);
  const MotionCommand c3 = Controller(params(true)).step(s3, f, kDt, rng3);
  EXPECT_EQ(s2.mode, Mode::kTurning) << "2D: the IR sensors guard the approach";
  EXPECT_EQ(s2.target_id, -1);
  EXPECT_EQ(s2.approached_id, 3) << "the approach's clock is kept for the way back";
  EXPECT_EQ(c2.linear_mps, 0.0);
  EXPECT_NE(c2.angular_radps, 0.0);
  EXPECT_EQ(s3.mode, Mode::kCatchingTarget) << "3D: the approach holds its course";
  EXPECT_EQ(s3.target_id, 3);
  EXPECT_GT(c3.linear_mps, 0.0);
  EXPECT_FALSE(c2.claim_target || c3.claim_target);
}

TEST(ControllerGeometry, OnlyTheSpatialWalkStartsAnApproachWhileTurning) {
  ControllerState turning = walking();
  turning.mode = Mode::kTurning;
  start_turn(turning.wave, 1.0);
  for (bool three_d : {false, true}) {
    ControllerState s = turning;
    Rng rng(1);
    Controller(params(three_d)).step(s, open(0.8), kDt, rng);
    EXPECT_EQ(s.mode, three_d ? Mode::kCatchingTarget : Mode::kTurning) << "three_d " << three_d;
  }
}

TEST(ControllerGeometry, TheKeptControllerAndTheOneOffStepAgreeBitForBit) {
  for (bool three_d : {false, true}) {
    const ControllerParams p = params(three_d);
    const Controller dut(p);
    ControllerState kept, one_off;
    Rng rng_kept(9), rng_one_off(9);
    Rng world(5);
    double max_heave_mps = 0.0;
    for (int k = 0; k < 4000; ++k) {
      SensorFrame f = open(world.uniform(0.2, 3.0));
      f.beacons[0].repelling = world.uniform01() < 0.3;
      f.beacons[0].elevation_rad = three_d ? world.uniform(-1.0, 1.0) : 0.0;
      f.ir_ranges_m[static_cast<size_t>(k % kJasmineIrCount)] = world.uniform(0.0, 0.4);
      f.clearance_below_m = world.uniform(0.0, 3.0);
      f.neighbours.push_back({1, world.uniform(0.1, 2.0), world.uniform(-3.0, 3.0), 0.0});
      const MotionCommand a = dut.step(kept, f, kDt, rng_kept);
      const MotionCommand b = step(p, one_off, f, kDt, rng_one_off);
      ASSERT_EQ(a.linear_mps, b.linear_mps) << k;
      ASSERT_EQ(a.angular_radps, b.angular_radps) << k;
      ASSERT_EQ(a.vertical_mps, b.vertical_mps) << k;
      ASSERT_EQ(a.claim_target, b.claim_target) << k;
      ASSERT_EQ(kept.mode, one_off.mode) << k;
      max_heave_mps = std::max(max_heave_mps, std::abs(a.vertical_mps));
    }
    EXPECT_EQ(max_heave_mps > 0.0, three_d) << "the geometry params.three_d names";
    EXPECT_EQ(dut.params().three_d, three_d);
    // The run visits the states whose rules differ between the geometries.
    EXPECT_GT(kept.counters.claims_sent, 0u);
    EXPECT_GT(kept.counters.field_entries, 0u);
    EXPECT_GT(kept.counters.steps_cut_short, 0u);
  }
}

}  // namespace
}  // namespace levyswarm::agents
