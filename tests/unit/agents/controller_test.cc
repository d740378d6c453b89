#include "levyswarm/agents/controller.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace levyswarm::agents {
namespace {

constexpr double kDt = 0.032;
constexpr double kPi = std::numbers::pi;

SensorFrame clear_frame() {
  SensorFrame f;
  f.ir_max_range_m = 0.4;
  f.ir_ranges_m.assign(kJasmineIrCount, 0.4);
  return f;
}

// A controller with a fixed 0.6 m step at 0.6 m/s: one second of walking per step.
ControllerParams fixed_params() {
  ControllerParams p = preset(Strategy::kFixed);
  p.steps.fixed_step_m = 0.6;
  p.turn.turn_duration_s = 0.5;
  return p;
}

struct Dut {
  explicit Dut(ControllerParams params, uint64_t seed = 7) : p(std::move(params)), rng(seed) {}
  MotionCommand tick(const SensorFrame& f = clear_frame()) { return step(p, s, f, kDt, rng); }
  ControllerParams p;
  ControllerState s;
  Rng rng;
};

// The heading change of each of the first n turns after the first (on open floor), each turn
// at the rate bound (a turn to a drawn heading at the fastest rate).
std::vector<double> turn_angles(Dut& dut, std::size_t n, double bound_radps) {
  std::vector<double> angles;
  uint64_t turns = 0;
  double angle = 0.0;
  for (int i = 0; i < 400000 && angles.size() < n; ++i) {
    const MotionCommand c = dut.tick();
    if (dut.s.counters.turns != turns) {
      if (turns > 0) angles.push_back(angle);
      turns = dut.s.counters.turns;
      angle = 0.0;
      EXPECT_DOUBLE_EQ(std::abs(dut.s.turn_rate_radps), bound_radps);
    }
    if (dut.s.mode == Mode::kTurning) angle += c.angular_radps * kDt;
  }
  return angles;
}

TEST(Controller, StartsWalkingAStepAtSpeedK) {
  Dut dut(fixed_params());
  const MotionCommand c = dut.tick();
  EXPECT_EQ(dut.s.mode, Mode::kCollisionAvoidance);
  EXPECT_DOUBLE_EQ(c.linear_mps, 0.6);
  EXPECT_DOUBLE_EQ(c.angular_radps, 0.0);
  EXPECT_EQ(dut.s.counters.steps_started, 1u);
  EXPECT_FALSE(c.claim_target.has_value());
}

TEST(Controller, SquareWaveAlternatesWalkAndTurn) {
  Dut dut(fixed_params());
  // 1 s of walking is ceil(1 / 0.032) = 32 ticks with L = 1, then L = 0.
  int walking = 0;
  while (dut.tick().linear_mps > 0.0) ++walking;
  EXPECT_EQ(walking, 32);
  EXPECT_EQ(dut.s.mode, Mode::kTurning);
  EXPECT_EQ(dut.s.wave.level, 0);
  EXPECT_EQ(dut.s.counters.turns, 1u);
  // 0.5 s of turning: the tick that began the turn plus 15 more, all with v = 0 and one omega.
  const double omega = dut.s.turn_rate_radps;
  int turning = 1;
  for (;;) {
    const MotionCommand c = dut.tick();
    if (c.linear_mps > 0.0) break;
    EXPECT_DOUBLE_EQ(c.angular_radps, omega);
    ++turning;
  }
  EXPECT_EQ(turning, 16);
  EXPECT_EQ(dut.s.mode, Mode::kCollisionAvoidance);
  EXPECT_EQ(dut.s.counters.steps_started, 2u);
}

TEST(Controller, TurnRatesAreGaussianWithConfiguredSpread) {
  ControllerParams p = fixed_params();
  p.turn.turn_rate_stddev_radps = 0.8;
  p.max_turn_rate_radps = 100.0;
  Dut dut(p);
  double sum = 0, sum2 = 0;
  int n = 0;
  uint64_t turns = 0;
  for (int i = 0; i < 200000; ++i) {
    dut.tick();
    if (dut.s.counters.turns != turns) {
      turns = dut.s.counters.turns;
      sum += dut.s.turn_rate_radps;
      sum2 += dut.s.turn_rate_radps * dut.s.turn_rate_radps;
      ++n;
    }
  }
  ASSERT_GT(n, 3000);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(sd, 0.8, 0.04);
}

TEST(Controller, ObstacleAheadEndsTheStepAndTurnsAway) {
  Dut dut(fixed_params());
  dut.tick();
  SensorFrame f = clear_frame();
  f.ir_ranges_m[1] = 0.05;  // sensor at +60 deg: obstacle front-left
  const MotionCommand c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kTurning);
  EXPECT_EQ(dut.s.counters.steps_cut_short, 1u);
  EXPECT_DOUBLE_EQ(c.linear_mps, 0.0);
  EXPECT_LT(c.angular_radps, -0.99) << "turns clockwise, away from the left";

  Dut right(fixed_params());
  right.tick();
  f = clear_frame();
  f.ir_ranges_m[5] = 0.05;  // -60 deg: front-right
  EXPECT_GT(right.tick(f).angular_radps, 0.99);
}

TEST(Controller, ObstacleBehindDoesNotInterruptTheStep) {
  Dut dut(fixed_params());
  dut.tick();
  SensorFrame f = clear_frame();
  f.ir_ranges_m[3] = 0.01;  // 180 deg
  EXPECT_DOUBLE_EQ(dut.tick(f).linear_mps, 0.6);
  EXPECT_EQ(dut.s.mode, Mode::kCollisionAvoidance);
}

TEST(Controller, NeighbourInRangeEntersPotentialFieldAndMovesAway) {
  Dut dut(preset(Strategy::kLevyApf));
  dut.tick();
  SensorFrame f = clear_frame();
  f.neighbours.push_back({4, 0.6, kPi / 2, 0.0});  // to the left
  const MotionCommand c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kPotentialField);
  EXPECT_EQ(dut.s.counters.field_entries, 1u);
  EXPECT_LT(c.angular_radps, 0.0) << "turns right, away from a neighbour on the left";
  // Neighbour behind: the force points ahead, so the robot drives straight on at full speed.
  f.neighbours = {{4, 0.6, kPi, 0.0}};
  const MotionCommand ahead = dut.tick(f);
  EXPECT_NEAR(ahead.linear_mps, 0.6, 1e-12);
  EXPECT_NEAR(ahead.angular_radps, 0.0, 1e-9);
  // Once no neighbour is within rho_0, a fresh Levy step begins.
  const uint64_t steps = dut.s.counters.steps_started;
  dut.tick();
  EXPECT_EQ(dut.s.mode, Mode::kCollisionAvoidance);
  EXPECT_EQ(dut.s.counters.steps_started, steps + 1);
}

TEST(Controller, EveryCutStepIsCountedByItsCause) {
  // A long fixed step, so that every cause meets a walk with most of its step left.
  ControllerParams p = preset(Strategy::kLevyApf);
  p.steps.generator = StepGenerator::kFixed;
  p.steps.fixed_step_m = 30.0;
  auto total = [](const ControllerCounters& c) {
    return c.steps_cut_by_obstacle + c.steps_cut_by_field + c.steps_cut_by_pheromone +
           c.steps_cut_by_target;
  };
  Dut dut(p);
  dut.tick();
  SensorFrame wall = clear_frame();
  wall.ir_ranges_m[0] = 0.05;
  dut.tick(wall);
  EXPECT_EQ(dut.s.counters.steps_cut_by_obstacle, 1u);
  while (dut.s.mode != Mode::kCollisionAvoidance) dut.tick();
  SensorFrame robot = clear_frame();
  robot.neighbours = {{4, 0.6, kPi / 2, 0.0}};
  dut.tick(robot);
  EXPECT_EQ(dut.s.counters.steps_cut_by_field, 1u);
  dut.tick();  // the field lets go: a fresh step
  ASSERT_EQ(dut.s.mode, Mode::kCollisionAvoidance);
  SensorFrame signal = clear_frame();
  signal.beacons = {{4, 2.9, 0.5, 0.0, true}};
  dut.tick(signal);
  EXPECT_EQ(dut.s.counters.steps_cut_by_pheromone, 1u);
  while (dut.s.mode != Mode::kCollisionAvoidance) dut.tick(signal);
  SensorFrame target = signal;
  target.beacons.push_back({5, 0.9, 0.0, 0.0, false});
  dut.tick(target);
  EXPECT_EQ(dut.s.mode, Mode::kCatchingTarget);
  EXPECT_EQ(dut.s.counters.steps_cut_by_target, 1u);
  EXPECT_EQ(dut.s.counters.steps_cut_short, 4u);
  EXPECT_EQ(dut.s.counters.steps_cut_short, total(dut.s.counters));

  // A step used up is not cut: the obstacle at its very end turns the robot without a count.
  Dut end(fixed_params());
  end.tick();
  while (end.s.wave.remaining_s > 0.0 || end.s.mode != Mode::kCollisionAvoidance) end.tick();
  end.tick(wall);
  EXPECT_EQ(end.s.counters.steps_cut_short, 0u);
}

TEST(Controller, ResumeStepWalksTheRestOfTheStepTheFieldInterrupted) {
  ControllerParams p = preset(Strategy::kLevyApf);
  p.steps.generator = StepGenerator::kFixed;
  p.steps.fixed_step_m = 6.0;  // 10 s of walking
  p.potential_field.after = AfterField::kResumeStep;
  Dut dut(p);
  for (int i = 0; i < 10; ++i) dut.tick();
  const double left_s = dut.s.wave.remaining_s;
  SensorFrame robot = clear_frame();
  robot.neighbours = {{4, 0.6, kPi, 0.0}};  // behind: the field drives straight on
  for (int i = 0; i < 5; ++i) dut.tick(robot);
  EXPECT_EQ(dut.s.mode, Mode::kPotentialField);
  dut.tick();
  EXPECT_EQ(dut.s.mode, Mode::kCollisionAvoidance);
  EXPECT_EQ(dut.s.counters.steps_started, 1u) << "no fresh step";
  EXPECT_EQ(dut.s.counters.steps_cut_short, 0u);
  EXPECT_NEAR(dut.s.wave.remaining_s, left_s - kDt, 1e-9) << "the walk goes on where it was";

  p.potential_field.after = AfterField::kFreshStep;
  Dut fresh(p);
  for (int i = 0; i < 10; ++i) fresh.tick();
  for (int i = 0; i < 5; ++i) fresh.tick(robot);
  fresh.tick();
  EXPECT_EQ(fresh.s.counters.steps_started, 2u);
  EXPECT_EQ(fresh.s.counters.steps_cut_by_field, 1u);
}

TEST(Controller, UniformTurnFacesAUniformHeadingAtTheFastestRate) {
  ControllerParams p = fixed_params();
  p.turn.model = TurnModel::kUniform;
  Dut dut(p);
  // |omega| is the bound, the duration |angle| / bound.
  const std::vector<double> angles = turn_angles(dut, 4000, p.max_turn_rate_radps);
  ASSERT_EQ(angles.size(), 4000u);
  // Uniform on [-pi, pi): mean 0, mean |angle| pi/2, E[cos] 0 (the Gaussian turn's is ~0.32).
  double sum = 0, sum_abs = 0, sum_cos = 0;
  for (double a : angles) {
    sum += a;
    sum_abs += std::abs(a);
    sum_cos += std::cos(a);
  }
  const double n = static_cast<double>(angles.size());
  EXPECT_NEAR(sum / n, 0.0, 0.1);
  EXPECT_NEAR(sum_abs / n, kPi / 2, 0.08);
  EXPECT_NEAR(sum_cos / n, 0.0, 0.05);
  EXPECT_EQ(turn_model_from_string("uniform"), TurnModel::kUniform);
  EXPECT_THROW(turn_model_from_string("levy"), std::invalid_argument);
  // A 3D walk has no use for it: refused in one line.
  p.three_d = true;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

TEST(Controller, NeighbourBeyondRho0OrFieldOffIsIgnored) {
  Dut far(preset(Strategy::kLevyApf));
  far.tick();
  SensorFrame f = clear_frame();
  f.neighbours.push_back({4, far.p.potential_field.rho0_m + 0.1, 0.0, 0.0});
  far.tick(f);
  EXPECT_NE(far.s.mode, Mode::kPotentialField);

  Dut levy(preset(Strategy::kLevy));
  levy.tick();
  f.neighbours = {{4, 0.3, 0.0, 0.0}};
  levy.tick(f);
  EXPECT_NE(levy.s.mode, Mode::kPotentialField);
  EXPECT_EQ(levy.s.counters.field_entries, 0u);
}

TEST(Controller, CatchesATargetThenAvoidsItsPheromone) {
  ControllerParams p = fixed_params();
  p.pheromone.model = PheromoneModel::kAvoid;
  Dut dut(p);
  dut.tick();
  SensorFrame f = clear_frame();
  f.beacons.push_back({2, 0.9, 0.4, 0.0, false});
  MotionCommand c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kCatchingTarget);
  EXPECT_EQ(dut.s.target_id, 2);
  EXPECT_GT(c.angular_radps, 0.0) << "turns toward a target on the left";
  EXPECT_EQ(c.linear_mps, 0.0) << "eq. 9: in place while the heading error is large";
  f.beacons = {{2, 0.9, 0.05, 0.0, false}};
  c = dut.tick(f);
  EXPECT_DOUBLE_EQ(c.linear_mps, 0.6) << "aligned: straight at k";
  EXPECT_EQ(c.angular_radps, 0.0);
  EXPECT_FALSE(c.claim_target.has_value()) << "too far to claim";
  // Within the catch range it stops and claims, every step until the target is marked found.
  f.beacons = {{2, 0.3, 0.0, 0.0, false}};
  c = dut.tick(f);
  ASSERT_TRUE(c.claim_target.has_value());
  EXPECT_EQ(*c.claim_target, 2);
  EXPECT_DOUBLE_EQ(c.linear_mps, 0.0);
  EXPECT_TRUE(dut.tick(f).claim_target.has_value());
  EXPECT_EQ(dut.s.counters.claims_sent, 2u);
  // Found: the beacon is now repelling. The robot turns to a new direction...
  f.beacons = {{2, 0.3, 0.0, 0.0, true}};
  c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kTurning);
  EXPECT_FALSE(c.claim_target.has_value());
  // ...and once walking again, steers away from the pheromone: first by turning in place.
  for (int i = 0; i < 100 && dut.s.mode == Mode::kTurning; ++i) dut.tick(f);
  f.beacons = {{2, 1.5, 0.2, 0.0, true}};  // ahead-left
  c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kAvoidingPheromone);
  EXPECT_LT(c.angular_radps, 0.0);
  EXPECT_EQ(c.linear_mps, 0.0);
  EXPECT_EQ(dut.s.counters.pheromone_entries, 1u);
  // Facing away (the signal behind), it walks on at k while it still hears it.
  f.beacons = {{2, 1.5, kPi, 0.0, true}};
  c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kAvoidingPheromone);
  EXPECT_DOUBLE_EQ(c.linear_mps, 0.6);
}

TEST(Controller, PheromoneOffIgnoresRepellingBeacons) {
  ControllerParams p = fixed_params();
  p.pheromone.model = PheromoneModel::kOff;
  Dut dut(p);
  dut.tick();
  SensorFrame f = clear_frame();
  f.beacons = {{2, 1.0, 0.0, 0.0, true}};
  EXPECT_DOUBLE_EQ(dut.tick(f).linear_mps, 0.6);
  EXPECT_EQ(dut.s.mode, Mode::kCollisionAvoidance);
}

TEST(Controller, DisperseEndsTheStepOnEnteringThenIgnoresTheSignalUntilLeft) {
  ControllerParams p = fixed_params();
  p.steps.fixed_step_m = 30.0;  // one long step: any new step would show in steps_started
  ASSERT_EQ(p.pheromone.model, PheromoneModel::kDisperse) << "the default model";
  Dut dut(p);
  dut.tick();
  SensorFrame f = clear_frame();
  f.beacons = {{4, 2.9, 0.5, 0.0, true}};  // entering the disc ahead-left
  MotionCommand c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kTurning);
  EXPECT_EQ(dut.s.counters.dispersals, 1u);
  EXPECT_EQ(c.linear_mps, 0.0);
  // Eq. 9's turn phase: one Gaussian omega for turn_duration_s, then a fresh step.
  const double omega = dut.s.turn_rate_radps;
  int turning = 1;
  while (dut.s.mode == Mode::kTurning && turning < 500) {
    c = dut.tick(f);
    if (dut.s.mode == Mode::kTurning) {
      EXPECT_EQ(c.angular_radps, omega);
    }
    ++turning;
  }
  EXPECT_NEAR(turning * kDt, p.turn.turn_duration_s, 2 * kDt);
  EXPECT_EQ(dut.s.counters.steps_started, 2u);
  // Inside the disc the signal is ignored: it walks straight, even toward it.
  f.beacons = {{4, 2.0, 0.0, 0.0, true}};
  for (int i = 0; i < 50; ++i) {
    c = dut.tick(f);
    ASSERT_DOUBLE_EQ(c.linear_mps, 0.6);
    ASSERT_EQ(c.angular_radps, 0.0);
  }
  EXPECT_EQ(dut.s.counters.dispersals, 1u);
  EXPECT_EQ(dut.s.counters.pheromone_entries, 0u);
  // Left and entered again: a second dispersal.
  dut.tick(clear_frame());
  dut.tick(f);
  EXPECT_EQ(dut.s.counters.dispersals, 2u);
  EXPECT_EQ(dut.s.mode, Mode::kTurning);
}

TEST(Controller, ReflectTurnsToFaceAwayFromTheSignal) {
  ControllerParams p = fixed_params();
  p.steps.fixed_step_m = 30.0;
  p.pheromone.model = PheromoneModel::kReflect;
  Dut dut(p);
  dut.tick();
  SensorFrame f = clear_frame();
  f.beacons = {{4, 2.9, 0.5, 0.0, true}};
  const MotionCommand c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kTurning);
  EXPECT_LT(c.angular_radps, 0.0) << "turns right, away from a signal on the left";
  // pi - 0.5 rad at the fastest rate, then a fresh step.
  int turning = 1;
  while (dut.s.mode == Mode::kTurning && turning < 500) {
    dut.tick(f);
    ++turning;
  }
  EXPECT_NEAR(turning * kDt, (kPi - 0.5) / p.max_turn_rate_radps, 2 * kDt);
  EXPECT_EQ(dut.s.counters.steps_started, 2u);
  EXPECT_EQ(dut.s.counters.dispersals, 1u);
}

TEST(Controller, AnUnfoundTargetWinsOverThePheromoneInEveryModel) {
  for (PheromoneModel m : {PheromoneModel::kAvoid, PheromoneModel::kDisperse,
                           PheromoneModel::kDecay, PheromoneModel::kOff, PheromoneModel::kReflect}) {
    ControllerParams p = fixed_params();
    p.pheromone.model = m;
    Dut dut(p);
    dut.tick();
    SensorFrame f = clear_frame();
    // Entering a found target's disc and seeing an unfound target in the same frame.
    f.beacons = {{1, 1.0, 0.0, 0.0, true}, {2, 0.8, 0.05, 0.0, false}};
    const MotionCommand c = dut.tick(f);
    EXPECT_EQ(dut.s.mode, Mode::kCatchingTarget) << to_string(m);
    EXPECT_EQ(dut.s.target_id, 2) << to_string(m);
    EXPECT_DOUBLE_EQ(c.linear_mps, 0.6) << to_string(m);
  }
}

TEST(Controller, PheromoneModelNames) {
  for (PheromoneModel m : {PheromoneModel::kAvoid, PheromoneModel::kDisperse,
                           PheromoneModel::kDecay, PheromoneModel::kOff, PheromoneModel::kReflect})
    EXPECT_EQ(pheromone_model_from_string(to_string(m)), m);
  EXPECT_THROW(pheromone_model_from_string("attract"), std::invalid_argument);
}

TEST(Controller, CatchingIsEnteredFromWalkingNotWhileTurning) {
  Dut dut(fixed_params());
  SensorFrame f = clear_frame();
  while (dut.s.mode != Mode::kTurning) dut.tick();  // the first step used up
  f.beacons = {{5, 0.8, 0.0, 0.0, false}};
  dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kTurning) << "Fig. 4: catching target is entered from walking";
  while (dut.s.mode == Mode::kTurning) dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kCollisionAvoidance) << "the walk's first tick";
  dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kCatchingTarget);
}

TEST(Controller, CatchingHasPriorityOverNeighbours) {
  Dut dut(preset(Strategy::kLevyApf));
  dut.tick();
  SensorFrame f = clear_frame();
  f.neighbours = {{1, 0.4, 0.0, 0.0}};
  f.beacons = {{5, 0.8, 0.0, 0.0, false}};
  dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kCatchingTarget);
  EXPECT_EQ(dut.s.counters.field_entries, 0u);
}

TEST(Controller, TheApproachAvoidsObstaclesAndKeepsItsClock) {
  ControllerParams p = fixed_params();
  p.catching.approach_timeout_s = 1.0;
  Dut dut(p);
  dut.tick();
  SensorFrame f = clear_frame();
  f.beacons = {{5, 0.8, 0.0, 0.0, false}};
  for (int i = 0; i < 10; ++i) dut.tick(f);
  ASSERT_EQ(dut.s.mode, Mode::kCatchingTarget);
  const double approached = dut.s.approach_s;
  f.ir_ranges_m[0] = 0.05;  // an obstacle between the robot and the target
  const MotionCommand c = dut.tick(f);
  EXPECT_EQ(dut.s.mode, Mode::kTurning) << "the approach turns away from the obstacle";
  EXPECT_EQ(c.linear_mps, 0.0);
  EXPECT_NE(c.angular_radps, 0.0);
  f.ir_ranges_m[0] = 0.4;
  while (dut.s.mode != Mode::kCatchingTarget) dut.tick(f);
  EXPECT_GT(dut.s.approach_s, approached) << "back to the same target, the clock goes on";
}

TEST(Controller, SteeringNeverTurnsAndTranslatesAtOnceIn2D) {
  // Eq. 9: x' = L k cos(theta), theta' = (1 - L) omega.
  for (Strategy strategy : {Strategy::kLevyApf, Strategy::kLevy, Strategy::kFixed}) {
    for (PheromoneModel m : {PheromoneModel::kAvoid, PheromoneModel::kDisperse, PheromoneModel::kReflect}) {
      ControllerParams p = preset(strategy);
      p.pheromone.model = m;
      Dut dut(p, 5);
      Rng scene(77);
      for (int i = 0; i < 20000; ++i) {
        SensorFrame f = clear_frame();
        if (scene.uniform01() < 0.05) f.ir_ranges_m[scene.below(6)] = 0.05;
        if (scene.uniform01() < 0.3) f.neighbours = {{1, scene.uniform(0.2, 1.6), scene.uniform(-kPi, kPi), 0.0}};
        if (scene.uniform01() < 0.3)
          f.beacons = {{static_cast<int32_t>(scene.below(3)), scene.uniform(0.2, 3.0),
                        scene.uniform(-kPi, kPi), 0.0, scene.uniform01() < 0.6}};
        const MotionCommand c = dut.tick(f);
        ASSERT_FALSE(c.linear_mps > 0.0 && c.angular_radps != 0.0)
            << to_string(strategy) << " " << to_string(m) << " tick " << i << " in "
            << to_string(dut.s.mode);
      }
    }
  }
}

TEST(Controller, TimeInEachModeAddsUpToTheControllersClock) {
  Dut dut(preset(Strategy::kLevyApf), 3);
  SensorFrame f = clear_frame();
  for (int i = 0; i < 5000; ++i) {
    f.neighbours.clear();
    if (i % 300 < 40) f.neighbours = {{1, 0.7, 0.3, 0.0}};
    dut.tick(f);
  }
  double total = 0;
  for (double t : dut.s.counters.time_in_mode_s) total += t;
  EXPECT_NEAR(total, dut.s.time_s, 1e-9);
  EXPECT_GT(dut.s.counters.time_in_mode_s[static_cast<int>(Mode::kPotentialField)], 0.0);
  EXPECT_GT(dut.s.counters.time_in_mode_s[static_cast<int>(Mode::kTurning)], 0.0);
}

TEST(Controller, AbandonsAnUnreachableTargetAfterTimeout) {
  ControllerParams p = fixed_params();
  p.catching.approach_timeout_s = 1.0;
  p.catching.ignore_after_timeout_s = 2.0;
  Dut dut(p);
  SensorFrame f = clear_frame();
  f.beacons = {{3, 0.9, 0.0, 0.0, false}};
  int ticks = 0;
  while (dut.s.counters.approaches_abandoned == 0 && ticks < 1000) {
    dut.tick(f);
    ++ticks;
  }
  EXPECT_EQ(ticks, 32) << "abandoned on the first tick past 1 s: 32 x 32 ms = 1.024 s";
  EXPECT_EQ(dut.s.mode, Mode::kTurning);
  // Ignored for 2 s, then tried again.
  int until_retry = 0;
  while (dut.s.mode != Mode::kCatchingTarget && until_retry < 1000) {
    dut.tick(f);
    ++until_retry;
  }
  // From the first walking tick after the 2 s (Fig. 4: catching is entered from walking; the
  // robot may be in a 0.5 s turn when the 2 s are up).
  EXPECT_GE(until_retry * kDt, 2.0 - kDt);
  EXPECT_LE(until_retry * kDt, 2.0 + 0.5 + 2 * kDt);
}

// Two robots that start 0.4 m apart, simulated with eq. 9's kinematics: the time until they
// are out of each other's field (rho_0), in seconds.
double separation_time_s(double k_rep) {
  ControllerParams p = preset(Strategy::kLevyApf);
  p.potential_field.k_rep = k_rep;
  Dut a(p, 21), b(p, 22);
  double ax = 0.0, ay = 0.0, ath = 0.3, bx = 0.4, by = 0.0, bth = 2.0;
  for (int i = 0; i < 10000; ++i) {
    const double dx = bx - ax, dy = by - ay, d = std::hypot(dx, dy);
    if (d > p.potential_field.rho0_m) return i * kDt;
    SensorFrame fa = clear_frame(), fb = clear_frame();
    fa.neighbours = {{1, d, std::remainder(std::atan2(dy, dx) - ath, 2 * kPi), 0.0}};
    fb.neighbours = {{0, d, std::remainder(std::atan2(-dy, -dx) - bth, 2 * kPi), 0.0}};
    const MotionCommand ca = a.tick(fa), cb = b.tick(fb);
    ax += ca.linear_mps * std::cos(ath) * kDt;
    ay += ca.linear_mps * std::sin(ath) * kDt;
    ath += ca.angular_radps * kDt;
    bx += cb.linear_mps * std::cos(bth) * kDt;
    by += cb.linear_mps * std::sin(bth) * kDt;
    bth += cb.angular_radps * kDt;
  }
  return 1e9;
}

TEST(Controller, AStrongerFieldPushesTwoRobotsApartFaster) {
  const double weak = separation_time_s(0.05);
  const double mid = separation_time_s(0.5);
  const double strong = separation_time_s(8.0);
  EXPECT_LT(strong, mid);
  EXPECT_LT(mid, weak);
  EXPECT_LT(weak, 100.0) << "even a weak field lets the pair go (min_speed_mps)";
}

TEST(Controller, KRepZeroIsTheFieldSwitchedOff) {
  ControllerParams zero = preset(Strategy::kLevyApf);
  zero.potential_field.k_rep = 0.0;
  EXPECT_NO_THROW(validate(zero));
  Dut with_zero(zero, 9), off(preset(Strategy::kLevy), 9);
  Rng scene(5);
  for (int i = 0; i < 20000; ++i) {
    SensorFrame f = clear_frame();
    if (scene.uniform01() < 0.5) f.neighbours = {{1, scene.uniform(0.2, 1.4), scene.uniform(-kPi, kPi), 0.0}};
    if (scene.uniform01() < 0.05) f.ir_ranges_m[0] = 0.05;
    const MotionCommand a = with_zero.tick(f), b = off.tick(f);
    ASSERT_EQ(a.linear_mps, b.linear_mps) << i;
    ASSERT_EQ(a.angular_radps, b.angular_radps) << i;
    ASSERT_EQ(with_zero.s.mode, off.s.mode) << i;
  }
  EXPECT_EQ(with_zero.s.counters.field_entries, 0u);
}

TEST(Controller, SameSeedSameCommandsAndDifferentSeedsDiffer) {
  auto run = [](uint64_t seed) {
    Dut dut(preset(Strategy::kLevyApf), seed);
    std::vector<double> out;
    for (int i = 0; i < 3000; ++i) {
      SensorFrame f = clear_frame();
      if (i % 97 < 5) f.ir_ranges_m[0] = 0.05;
      const MotionCommand c = dut.tick(f);
      out.push_back(c.linear_mps);
      out.push_back(c.angular_radps);
    }
    return out;
  };
  EXPECT_EQ(run(11), run(11));
  EXPECT_NE(run(11), run(12));
}

TEST(Controller, CommandIsBoundedForAnyInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double specials[] = {nan, inf, -inf, 1e300, -1e300, 0.0, -0.0, 1e-300, -5.0};
  for (Strategy strategy : {Strategy::kLevyApf, Strategy::kLevy, Strategy::kFixed}) {
    Dut dut(preset(strategy), 99);
    Rng fuzz(1234);
    auto pick = [&](double lo, double hi) {
      return fuzz.uniform01() < 0.2 ? specials[fuzz.below(std::size(specials))]
                                    : fuzz.uniform(lo, hi);
    };
    for (int i = 0; i < 20000; ++i) {
      SensorFrame f;
      f.ir_max_range_m = pick(0.0, 1.0);
      const auto n_ir = fuzz.below(9);
      for (uint64_t k = 0; k < n_ir; ++k) f.ir_ranges_m.push_back(pick(0.0, 0.5));
      for (uint64_t k = fuzz.below(4); k > 0; --k)
        f.neighbours.push_back({static_cast<int32_t>(k), pick(0.0, 2.0), pick(-4, 4), pick(-1, 1)});
      for (uint64_t k = fuzz.below(3); k > 0; --k)
        f.beacons.push_back({static_cast<int32_t>(fuzz.below(4)), pick(0.0, 3.0), pick(-4, 4),
                             pick(-1, 1), fuzz.uniform01() < 0.5});
      const double dt = fuzz.uniform01() < 0.05 ? specials[fuzz.below(std::size(specials))] : kDt;
      const MotionCommand c = step(dut.p, dut.s, f, dt, dut.rng);
      ASSERT_TRUE(std::isfinite(c.linear_mps) && std::isfinite(c.angular_radps) &&
                  std::isfinite(c.vertical_mps))
          << "tick " << i;
      ASSERT_GE(c.linear_mps, 0.0);
      ASSERT_LE(c.linear_mps, dut.p.speed_mps);
      ASSERT_LE(std::abs(c.angular_radps), dut.p.max_turn_rate_radps);
      ASSERT_LE(std::abs(c.vertical_mps), dut.p.max_vertical_mps);
      ASSERT_TRUE(std::isfinite(dut.s.time_s));
    }
    EXPECT_GT(dut.s.counters.invalid_readings, 0u);
  }
}

TEST(Controller, BoundCommandMapsNanToZero) {
  const ControllerParams p = preset(Strategy::kLevy);
  MotionCommand c;
  c.linear_mps = std::nan("");
  c.angular_radps = -1e9;
  c.vertical_mps = 1e9;
  c = bound_command(c, p);
  EXPECT_EQ(c.linear_mps, 0.0);
  EXPECT_EQ(c.angular_radps, -p.max_turn_rate_radps);
  EXPECT_EQ(c.vertical_mps, p.max_vertical_mps);
}

TEST(Controller, BallisticWalksOnUntilSomethingCutsTheWalk) {
  Dut dut(preset(Strategy::kBallistic));
  for (int i = 0; i < 20000; ++i) {  // 640 s of open floor: one walk, never a turn
    const MotionCommand c = dut.tick();
    ASSERT_DOUBLE_EQ(c.linear_mps, dut.p.speed_mps);
  }
  EXPECT_EQ(dut.s.counters.steps_started, 1u);
  EXPECT_EQ(dut.s.counters.turns, 0u);
  SensorFrame wall = clear_frame();
  wall.ir_ranges_m[0] = 0.05;
  dut.tick(wall);
  EXPECT_EQ(dut.s.mode, Mode::kTurning) << "contact: a random turn away";
  EXPECT_EQ(dut.s.counters.steps_cut_by_obstacle, 1u);
}

TEST(Controller, BrownianStepsAreExponentialWithTheBaselineMean) {
  ControllerParams p = preset(Strategy::kBrownian);
  p.steps.fixed_step_m = 2.0;
  Rng rng(3);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double l = sample_step_m(p.steps, rng);
    ASSERT_GE(l, 0.0);
    ASSERT_LE(l, p.steps.max_step_m);
    sum += l;
    sum2 += l * l;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 2.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 2.0, 0.03) << "an exponential's sd is its mean";
  EXPECT_NEAR(mean_step_m(p.steps), 2.0 * (1.0 - std::exp(-28.28 / 2.0)), 1e-12);
}

TEST(Controller, CorrelatedWalkTurnsHaveTheDeclaredMeanCosine) {
  for (double rho : {0.0, 0.5, 0.9}) {
    ControllerParams p = preset(Strategy::kCorrelated);
    p.steps.fixed_step_m = 0.6;
    p.turn.mean_cosine = rho;
    Dut dut(p);
    const std::vector<double> angles = turn_angles(dut, 4000, p.max_turn_rate_radps);
    ASSERT_EQ(angles.size(), 4000u);
    double sum_cos = 0;
    for (double a : angles) sum_cos += std::cos(a);
    // The ticks round each turn up by at most one 32 ms tick at 3 rad/s (0.096 rad): a bias of
    // about -0.03 at rho 0, plus a sampling error of about 0.011.
    EXPECT_NEAR(sum_cos / 4000.0, rho, 0.06) << "rho " << rho;
  }
  // And the draw itself, without the ticks' rounding.
  Rng rng(5);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) sum += std::cos(draw_wrapped_cauchy(0.7, rng));
  EXPECT_NEAR(sum / 100000, 0.7, 0.01);
}

TEST(Controller, PresetsAndStrategyNames) {
  EXPECT_TRUE(preset(Strategy::kLevyApf).potential_field.enabled);
  EXPECT_FALSE(preset(Strategy::kLevy).potential_field.enabled);
  EXPECT_EQ(preset(Strategy::kFixed).steps.generator, StepGenerator::kFixed);
  EXPECT_EQ(preset(Strategy::kLevy).steps.generator, StepGenerator::kMantegna);
  for (Strategy s : {Strategy::kLevyApf, Strategy::kLevy, Strategy::kFixed, Strategy::kBrownian,
                     Strategy::kCorrelated, Strategy::kBallistic})
    EXPECT_EQ(strategy_from_string(to_string(s)), s);
  EXPECT_EQ(strategy_names().size(), 6u);
  EXPECT_THROW(strategy_from_string("random"), std::invalid_argument);
  // The baselines: only L+P has the field; a Levy strategy after a baseline walks Levy steps.
  EXPECT_EQ(preset(Strategy::kBrownian).steps.generator, StepGenerator::kExponential);
  EXPECT_EQ(preset(Strategy::kCorrelated).steps.generator, StepGenerator::kFixed);
  EXPECT_EQ(preset(Strategy::kCorrelated).turn.model, TurnModel::kWrappedCauchy);
  EXPECT_EQ(preset(Strategy::kBallistic).steps.generator, StepGenerator::kBallistic);
  for (Strategy s : {Strategy::kBrownian, Strategy::kCorrelated, Strategy::kBallistic}) {
    EXPECT_FALSE(preset(s).potential_field.enabled);
    EXPECT_EQ(apply_strategy(preset(s), Strategy::kLevy).steps.generator, StepGenerator::kMantegna);
  }
  ControllerParams cms = preset(Strategy::kLevy);
  cms.steps.generator = StepGenerator::kCms;
  EXPECT_EQ(apply_strategy(cms, Strategy::kLevyApf).steps.generator, StepGenerator::kCms);
  EXPECT_TRUE(apply_strategy(cms, Strategy::kLevyApf).potential_field.enabled);
  EXPECT_EQ(apply_strategy(cms, Strategy::kFixed).steps.generator, StepGenerator::kFixed);
  EXPECT_EQ(apply_strategy(preset(Strategy::kFixed), Strategy::kLevy).steps.generator,
            StepGenerator::kMantegna);
  ControllerParams bad = preset(Strategy::kLevy);
  bad.speed_mps = -1;
  EXPECT_THROW(validate(bad), std::invalid_argument);
  EXPECT_NO_THROW(validate(preset(Strategy::kLevyApf)));
}

}  // namespace
}  // namespace levyswarm::agents
