#include "levyswarm/hw_bridge/bridge_loop.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace levyswarm::hw_bridge {
namespace {

constexpr int64_t kMs = 1000000;
constexpr int64_t kT0 = 1700000000LL * 1000000000LL;  // a wall-clock stamp, in ns

BodyCommand forward(double v) {
  BodyCommand c;
  c.linear_mps = v;
  c.angular_radps = 0.5;
  return c;
}

TEST(BridgeLoop, FramesCountFromZeroWithGrowingStamps) {
  BridgeLoop dut({});
  auto a = dut.next_frame(kT0);
  auto b = dut.next_frame(kT0 + 100 * kMs);
  auto c = dut.next_frame(kT0 + 50 * kMs);  // the wall clock stepped back
  EXPECT_EQ(a.step, 0u);
  EXPECT_EQ(b.step, 1u);
  EXPECT_EQ(c.step, 2u);
  EXPECT_GT(c.stamp_ns, b.stamp_ns);
}

TEST(BridgeLoop, AppliesTheLatestCommandUntilTheTimeout) {
  BridgeParams p;
  p.command_timeout_s = 0.5;
  BridgeLoop dut(p);
  auto f = dut.next_frame(kT0);
  EXPECT_EQ(dut.decide(kT0, true).linear_mps, 0.0);
  EXPECT_EQ(dut.state(), MotorState::kNoCommandYet);
  ASSERT_TRUE(dut.offer(forward(0.1), f.stamp_ns, kT0 + 10 * kMs));
  EXPECT_DOUBLE_EQ(dut.decide(kT0 + 20 * kMs, true).linear_mps, 0.1);
  EXPECT_DOUBLE_EQ(dut.decide(kT0 + 500 * kMs, true).linear_mps, 0.1);  // 490 ms old
  EXPECT_EQ(dut.state(), MotorState::kCommanded);
  EXPECT_EQ(dut.decide(kT0 + 520 * kMs, true).linear_mps, 0.0);        // 510 ms old
  EXPECT_EQ(dut.state(), MotorState::kCommandTimeout);
  EXPECT_EQ(dut.counters().watchdog_stops, 1u);
  // Stopped stays stopped until a new command, even if time were to go back.
  EXPECT_EQ(dut.decide(kT0 + 100 * kMs, true).linear_mps, 0.0);
}

TEST(BridgeLoop, StopsAtOnceWhenTheBusIsLost) {
  BridgeLoop dut({});
  auto f = dut.next_frame(kT0);
  ASSERT_TRUE(dut.offer(forward(0.1), f.stamp_ns, kT0 + kMs));
  EXPECT_EQ(dut.decide(kT0 + 2 * kMs, false).linear_mps, 0.0);
  EXPECT_EQ(dut.state(), MotorState::kBusLost);
  EXPECT_EQ(dut.counters().watchdog_stops, 1u);
}

TEST(BridgeLoop, StopsWhenTheWorldsClockGoesSilentThoughCommandsGoOn) {
  BridgeParams p;
  p.world_timeout_s = 0.3;
  BridgeLoop dut(p);
  // No world heard yet (a swarm of real robots only): commands drive the motors.
  auto f = dut.next_frame(kT0);
  ASSERT_TRUE(dut.offer(forward(0.1), f.stamp_ns, kT0 + kMs));
  EXPECT_DOUBLE_EQ(dut.decide(kT0 + 2 * kMs, true).linear_mps, 0.1);
  dut.world_heard(kT0 + 10 * kMs);
  int64_t t = kT0 + 10 * kMs;
  for (int i = 0; i < 20; ++i) {  // the agent keeps answering frames; the clock went silent
    t += 20 * kMs;
    f = dut.next_frame(t);
    ASSERT_TRUE(dut.offer(forward(0.1), f.stamp_ns, t + kMs));
    const double v = dut.decide(t + 2 * kMs, true).linear_mps;
    if (t + 2 * kMs - (kT0 + 10 * kMs) <= 300 * kMs) EXPECT_DOUBLE_EQ(v, 0.1) << i;
    else EXPECT_EQ(v, 0.0) << i;
  }
  EXPECT_EQ(dut.state(), MotorState::kWorldLost);
  EXPECT_EQ(dut.counters().watchdog_stops, 1u);  // one silence, one stop
  // The world is heard again: the next command drives again.
  dut.world_heard(t + 3 * kMs);
  f = dut.next_frame(t + 4 * kMs);
  ASSERT_TRUE(dut.offer(forward(0.1), f.stamp_ns, t + 5 * kMs));
  EXPECT_DOUBLE_EQ(dut.decide(t + 6 * kMs, true).linear_mps, 0.1);
  EXPECT_EQ(dut.state(), MotorState::kCommanded);
}

TEST(BridgeLoop, SenseToActIsTheAgeOfEachAcceptedCommandsFrame) {
  BridgeLoop dut({});
  // Ten frames answered 20..29 ms after their reading, one 150 ms late, one rejected.
  for (int i = 0; i < 10; ++i) {
    const auto f = dut.next_frame(kT0 + i * 100 * kMs);
    ASSERT_TRUE(dut.offer(forward(0.1), f.stamp_ns, f.stamp_ns + (20 + i) * kMs + kMs / 2));
  }
  const auto late = dut.next_frame(kT0 + 2000 * kMs);
  ASSERT_TRUE(dut.offer(forward(0.1), late.stamp_ns, late.stamp_ns + 150 * kMs));
  EXPECT_FALSE(dut.offer(forward(NAN), late.stamp_ns, late.stamp_ns + 1 * kMs));
  const LatencyHistogram& h = dut.counters().sense_to_act;
  EXPECT_EQ(h.count, 11u);
  EXPECT_EQ(h.quantile_ms(0.5), 26.0) << "the 6th of 11 (25.5 ms) is in [25, 26)";
  EXPECT_EQ(h.quantile_ms(0.99), 151.0);
  EXPECT_EQ(h.quantile_ms(0.0), 21.0);
  EXPECT_EQ(LatencyHistogram{}.quantile_ms(0.5), 0.0);
  LatencyHistogram far;
  far.add(5000 * kMs);  // past the last bin: counted there
  far.add(-kMs);        // a clock step back: the first bin
  EXPECT_EQ(far.quantile_ms(1.0), 1001.0);
  EXPECT_EQ(far.quantile_ms(0.5), 1.0);
}

TEST(BridgeLoop, RejectsCommandsOfNoFrameOfThisSessionAndStaleOnes) {
  BridgeLoop dut({});
  EXPECT_FALSE(dut.offer(forward(0.1), kT0, kT0));  // before any frame: a previous session's
  auto f = dut.next_frame(kT0);
  EXPECT_FALSE(dut.offer(forward(0.1), f.stamp_ns - 1, kT0));        // older than the session
  EXPECT_FALSE(dut.offer(forward(0.1), f.stamp_ns + 1, kT0));        // a frame not sent yet
  EXPECT_FALSE(dut.offer(forward(NAN), f.stamp_ns, kT0));            // not finite
  EXPECT_EQ(dut.counters().rejected, 4u);
  EXPECT_FALSE(dut.offer(forward(0.1), f.stamp_ns, kT0 + 600 * kMs));  // answers a 0.6 s old frame
  EXPECT_EQ(dut.counters().stale, 1u);
  EXPECT_EQ(dut.decide(kT0 + 600 * kMs, true).linear_mps, 0.0);
  EXPECT_EQ(dut.counters().commands, 0u);
}

TEST(BridgeLoop, ClampsToTheLimits) {
  BridgeParams p;
  p.max_linear_mps = 0.2;
  p.max_angular_radps = 1.0;
  BridgeLoop dut(p);
  auto f = dut.next_frame(kT0);
  BodyCommand c;
  c.linear_mps = 5.0;
  c.angular_radps = -9.0;
  ASSERT_TRUE(dut.offer(c, f.stamp_ns, kT0));
  const BodyCommand got = dut.decide(kT0, true);
  EXPECT_DOUBLE_EQ(got.linear_mps, 0.2);
  EXPECT_DOUBLE_EQ(got.angular_radps, -1.0);
}

TEST(BridgeLoop, ValidatesItsParameters) {
  BridgeParams p;
  p.rate_hz = 0;
  EXPECT_THROW(BridgeLoop{p}, std::invalid_argument);
  p = {};
  p.command_timeout_s = -1;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

TEST(BridgeLoop, TheNextDeadlineIsWhenTheLatestCommandTimesOut) {
  BridgeParams p;
  p.command_timeout_s = 0.4;
  BridgeLoop loop(p);
  EXPECT_FALSE(loop.next_deadline_ns());  // nothing to time out
  const int64_t s = 1'000'000'000;
  const auto f = loop.next_frame(10 * s);
  ASSERT_TRUE(loop.offer(BodyCommand{0.1, 0, 0}, f.stamp_ns, 10 * s + s / 10));
  ASSERT_TRUE(loop.next_deadline_ns());
  const int64_t at = *loop.next_deadline_ns();
  EXPECT_EQ(at, 10 * s + s / 10 + 4 * s / 10 + 1);
  // Just before, the motors follow; at the deadline they stop (the bridge wakes then).
  EXPECT_EQ(loop.decide(at - 2, true).linear_mps, 0.1);
  EXPECT_EQ(loop.decide(at, true).linear_mps, 0.0);
  EXPECT_EQ(loop.state(), MotorState::kCommandTimeout);
  EXPECT_FALSE(loop.next_deadline_ns());
  // The world's clock, once heard, has its own deadline.
  loop.world_heard(20 * s);
  EXPECT_EQ(*loop.next_deadline_ns(), 20 * s + 3 * s / 10 + 1);
}

}  // namespace
}  // namespace levyswarm::hw_bridge
