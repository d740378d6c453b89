#include "levyswarm/sim/lockstep.h"

#include <cmath>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "levyswarm/agents/rng.h"
#include "levyswarm/sim/embedded_run.h"

namespace levyswarm::sim {
namespace {

Trial small_trial(int period, int delay = 0) {
  config::RunConfig run = config::parse_run_config(
      "robots: 3\ntargets: 2\nmax_time_s: 2\nobstacles: {count: 4}\n", "small.yaml");
  run.seed = 5;
  run.control_period_steps = period;
  run.actuation_delay_steps = delay;
  return make_trial(run);
}

// Every robot's controller and stream, as the embedded run makes them, to drive the core by hand.
struct Controllers {
  Controllers(const Trial& trial, int n) : trial_(trial), states(n) {
    for (int i = 0; i < n; ++i) rngs.push_back(Rng::for_robot(trial.scenario.seed, static_cast<uint32_t>(i)));
  }
  agents::MotionCommand step(int i, const agents::SensorFrame& f) {
    return agents::step(trial_.controller, states[i], f, f.dt_s, rngs[i]);
  }
  const Trial& trial_;
  std::vector<agents::ControllerState> states;
  std::vector<Rng> rngs;
};

TEST(Lockstep, DecideIsAskedAtControlStepsOnlyWithTheStateOfThatStep) {
  const Trial trial = small_trial(3);
  Lockstep dut(trial);
  std::vector<uint64_t> asked;
  const Lockstep::Decide decide = [&](const std::vector<agents::SensorFrame>& readings,
                                      std::vector<agents::BodyCommand>& commands) {
    asked.push_back(dut.state().step);
    EXPECT_EQ(readings.size(), 3u);
    EXPECT_EQ(commands.size(), 3u);
    for (const auto& r : readings) EXPECT_EQ(r.step, dut.state().step);
  };
  for (int i = 0; i < 7; ++i) dut.step(decide);
  EXPECT_EQ(dut.state().step, 7u);
  EXPECT_EQ(asked, (std::vector<uint64_t>{0, 3, 6}));
}

TEST(Lockstep, CommandsHoldBetweenControlSteps) {
  const Trial trial = small_trial(4);
  Lockstep moving(trial), still(trial);
  const Lockstep::Decide go = [](const std::vector<agents::SensorFrame>&,
                                 std::vector<agents::BodyCommand>& commands) {
    for (auto& c : commands) c.linear_mps = 0.2;
  };
  const Lockstep::Decide stop = [](const std::vector<agents::SensorFrame>&,
                                   std::vector<agents::BodyCommand>&) {};
  for (int i = 0; i < 4; ++i) {
    moving.step(go);
    still.step(stop);
  }
  EXPECT_NE(world::state_hash(moving.state()), world::state_hash(still.state()));
  const auto& a = moving.state().bodies[0];
  const auto& b = world::init_state(trial.scenario).bodies[0];
  EXPECT_GT(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), 0.2 * 3 * trial.scenario.config.dt_s)
      << "the command of step 0 moved the body on steps 1-3 as well";
}

TEST(Lockstep, ClaimsAreJudgedAgainstTheGroundTruthOfTheirStep) {
  const Trial trial = small_trial(1);
  Lockstep dut(trial);
  // A robot far from every target claims one: rejected, counted, not found.
  dut.step([&](const std::vector<agents::SensorFrame>&, std::vector<agents::BodyCommand>&) {
    dut.claim(0, 0);
  });
  EXPECT_FALSE(dut.beacons().targets()[0].found);
  const RunResult r = dut.result("embedded", 0.0);
  EXPECT_EQ(r.claims_rejected, 1u);
  EXPECT_EQ(r.steps, 1u);
}

TEST(Lockstep, TheTimeLimitFinishesTheRun) {
  const Trial trial = small_trial(1);
  Lockstep dut(trial);
  const Lockstep::Decide none = [](const std::vector<agents::SensorFrame>&,
                                   std::vector<agents::BodyCommand>&) {};
  uint64_t steps = 0;
  while (!dut.finished()) {
    dut.step(none);
    ++steps;
  }
  EXPECT_NEAR(dut.state().time_s, 2.0, trial.scenario.config.dt_s);
  EXPECT_EQ(dut.result("embedded", 0.0).steps, steps);
  EXPECT_FALSE(dut.result("embedded", 0.0).all_found);
}

TEST(Lockstep, TheEmbeddedRunIsThisCoreDrivenByTheControllers) {
  const Trial trial = small_trial(2);
  const RunResult embedded = run_embedded(trial);
  // The same step, driven here by hand with the same brains, gives the same hash.
  Lockstep dut(trial);
  const int n = dut.robots();
  Controllers brains(trial, n);
  while (!dut.finished())
    dut.step([&](const std::vector<agents::SensorFrame>& readings,
                 std::vector<agents::BodyCommand>& commands) {
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(readings[i].dt_s, dut.control_dt_s());
        EXPECT_EQ(readings[i].ir_max_range_m, trial.scenario.config.ir.max_range_m);
        const auto cmd = brains.step(i, readings[i]);
        commands[i] = cmd;
        if (cmd.claim_target) dut.claim(i, *cmd.claim_target);
      }
    });
  EXPECT_EQ(dut.result("embedded", 0.0).state_hash, embedded.state_hash);
  EXPECT_EQ(dut.result("embedded", 0.0).steps, embedded.steps);
}

// lockstep.actuation_delay_steps = d: the answer to control step k's frames acts at control step
// k + d; before the first one acts, every body stands still, whatever a driver hands in.
TEST(Lockstep, WithADelayTheAnswerToAStepsFramesActsDControlStepsLater) {
  const Trial trial = small_trial(2, 3);
  Lockstep dut(trial);
  EXPECT_EQ(dut.delay_physics_steps(), 6u);
  std::vector<std::pair<uint64_t, std::optional<uint64_t>>> asked;
  const world::WorldState start = dut.state();
  while (dut.state().step < 10) {
    if (dut.at_control_step()) {
      asked.emplace_back(dut.state().step, dut.answered_step());
      for (std::size_t i = 0; i < start.bodies.size(); ++i) {
        const double moved = std::hypot(dut.state().bodies[i].x_m - start.bodies[i].x_m,
                                        dut.state().bodies[i].y_m - start.bodies[i].y_m);
        if (dut.state().step <= 6) { EXPECT_LT(moved, 1e-9) << "robot " << i << " moved before any answer acted"; }
        if (dut.state().step == 8) { EXPECT_GT(moved, 0.1 * 2 * trial.scenario.config.dt_s) << "robot " << i; }
      }
    }
    dut.step([](const std::vector<agents::SensorFrame>&, std::vector<agents::BodyCommand>& commands) {
      for (auto& c : commands) c.linear_mps = 0.2;
    });
  }
  using A = std::vector<std::pair<uint64_t, std::optional<uint64_t>>>;
  EXPECT_EQ(asked, (A{{0, std::nullopt}, {2, std::nullopt}, {4, std::nullopt}, {6, 0u}, {8, 2u}}));
}

TEST(Lockstep, TheEmbeddedRunWithADelayIsItsOwnDeterministicTrial) {
  const RunResult none = run_embedded(small_trial(1));
  const RunResult d1 = run_embedded(small_trial(1, 1));
  const RunResult d1_again = run_embedded(small_trial(1, 1));
  const RunResult d3 = run_embedded(small_trial(1, 3));
  EXPECT_EQ(d1.state_hash, d1_again.state_hash);
  EXPECT_NE(d1.state_hash, none.state_hash);
  EXPECT_NE(d3.state_hash, d1.state_hash);
  EXPECT_EQ(d3.actuation_delay_steps, 3);
  EXPECT_EQ(none.actuation_delay_steps, 0);
  EXPECT_EQ(d1.held_commands, 0u) << "the first d steps stand still, not held";
}

// The embedded run's rule, driven by hand: every brain answers at once, its answer queued for d
// control steps; its claims judged where the answer acts.
TEST(Lockstep, TheEmbeddedRunWithADelayIsThisCoreWithAQueueOfAnswers) {
  const Trial trial = small_trial(2, 2);
  const RunResult embedded = run_embedded(trial);
  Lockstep dut(trial);
  const int n = dut.robots();
  Controllers brains(trial, n);
  std::deque<std::vector<agents::MotionCommand>> queue;
  while (!dut.finished())
    dut.step([&](const std::vector<agents::SensorFrame>& readings, std::vector<agents::BodyCommand>& commands) {
      auto& now = queue.emplace_back();
      for (int i = 0; i < n; ++i) now.push_back(brains.step(i, readings[i]));
      if (!dut.answered_step()) return;
      for (int i = 0; i < n; ++i) {
        commands[i] = queue.front()[i];
        if (queue.front()[i].claim_target) dut.claim(i, *queue.front()[i].claim_target);
      }
      queue.pop_front();
    });
  EXPECT_EQ(queue.size(), 2u);  // the answers still in flight at the end
  EXPECT_EQ(dut.result("embedded", 0.0).state_hash, embedded.state_hash);
}

}  // namespace
}  // namespace levyswarm::sim
