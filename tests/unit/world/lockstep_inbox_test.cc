#include "lockstep_inbox.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace levyswarm::world_node {
namespace {

using Clock = LockstepInbox::Clock;
using std::chrono::milliseconds;
using Verdict = bus::CommandVerdict;

agents::BodyCommand forward(double v) {
  agents::BodyCommand c;
  c.linear_mps = v;
  return c;
}

// Two simulated robots, both with their topics matched.
void match_both(LockstepInbox& dut) {
  dut.set_matches(0, 1, 1);
  dut.set_matches(1, 1, 1);
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

const auto kNoResend = [](const std::vector<int>&) {};

TEST(LockstepInbox, ResendIntervalDoublesUpToOneSecond) {
  std::vector<long> ms;
  std::chrono::nanoseconds d = milliseconds(50);
  for (int i = 0; i < 7; ++i) {
    d = next_resend_interval(d);
    ms.push_back(static_cast<long>(std::chrono::duration_cast<milliseconds>(d).count()));
  }
  EXPECT_EQ(ms, (std::vector<long>{100, 200, 400, 800, 1000, 1000, 1000}));
}

TEST(LockstepInbox, EveryAnswerInEndsTheWaitAtOnce) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(3);
  dut.offer(0, Verdict::kAccepted, 3, forward(0.1));
  dut.offer(1, Verdict::kAccepted, 3, forward(0.2));
  std::vector<agents::BodyCommand> out(2);
  const auto start = Clock::now();
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 0u);
  EXPECT_LT(seconds_since(start), 1.0);
  EXPECT_DOUBLE_EQ(out[0].linear_mps, 0.1);
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.2);
  EXPECT_FALSE(out[0].held || out[1].held);
}

TEST(LockstepInbox, ASilentRobotIsHeldAtTheDeadline) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(0);
  dut.offer(0, Verdict::kAccepted, 0, forward(0.3));
  std::vector<agents::BodyCommand> out(2, forward(9.0));
  const auto start = Clock::now();
  EXPECT_EQ(dut.collect(Clock::now() + milliseconds(100), milliseconds(5000), kNoResend, out, stop), 1u);
  const double waited = seconds_since(start);
  EXPECT_GE(waited, 0.1);
  EXPECT_LT(waited, 3.0);
  EXPECT_FALSE(out[0].held);
  EXPECT_TRUE(out[1].held);
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.0);  // a held robot stands still
}

TEST(LockstepInbox, SilentRobotsAreResentToOnTheDoublingSchedule) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(7);
  dut.offer(0, Verdict::kAccepted, 7, forward(0.3));
  std::vector<Clock::time_point> calls;
  const auto start = Clock::now();
  std::vector<agents::BodyCommand> out(2);
  // Resends at >= 20, +40, +80, +160 ms (300 ms in all); a fifth would come after 620 ms.
  dut.collect(start + milliseconds(350), milliseconds(20),
              [&](const std::vector<int>& silent) {
                EXPECT_EQ(silent, std::vector<int>{1});
                calls.push_back(Clock::now());
              },
              out, stop);
  ASSERT_GE(calls.size(), 1u);
  EXPECT_LE(calls.size(), 4u);
  EXPECT_GE(calls[0] - start, milliseconds(20));
  for (std::size_t j = 1; j < calls.size(); ++j)
    EXPECT_GE(calls[j] - calls[j - 1], milliseconds(20 << j)) << "resend " << j;
  EXPECT_EQ(dut.resends(), calls.size());
}

TEST(LockstepInbox, AnAnswerToAResentFrameEndsTheWait) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(2);
  dut.offer(0, Verdict::kAccepted, 2, forward(0.3));
  int resends = 0;
  std::vector<agents::BodyCommand> out(2);
  const auto start = Clock::now();
  const uint64_t held = dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(10),
                                    [&](const std::vector<int>&) {
                                      ++resends;
                                      dut.offer(1, Verdict::kAccepted, 2, forward(0.4));
                                    },
                                    out, stop);
  EXPECT_EQ(held, 0u);
  EXPECT_EQ(resends, 1);
  EXPECT_LT(seconds_since(start), 5.0);
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.4);
}

TEST(LockstepInbox, ARobotWhoseCommandWriterIsGoneIsHeldWithoutWaiting) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.set_cmd_matched(1, 0);
  dut.expect(0);
  dut.offer(0, Verdict::kAccepted, 0, forward(0.3));
  std::vector<agents::BodyCommand> out(2);
  const auto start = Clock::now();
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 1u);
  EXPECT_LT(seconds_since(start), 5.0);
  EXPECT_TRUE(out[1].held);
  EXPECT_EQ(dut.missing_robots(), std::vector<int>{1});
  EXPECT_EQ(dut.matched_topics(1), 2);  // its sensors reader is still there
}

TEST(LockstepInbox, ARejectedAnswerToTheOpenStepHoldsTheRobotAndIsCounted) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(4);
  dut.offer(0, Verdict::kAccepted, 4, forward(0.3));
  dut.offer(1, Verdict::kNonFinite, 4, forward(0.5));
  std::vector<agents::BodyCommand> out(2);
  const auto start = Clock::now();
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 1u);
  EXPECT_LT(seconds_since(start), 5.0);
  EXPECT_TRUE(out[1].held);
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.0);
  EXPECT_EQ(dut.rejected(), 1u);
  EXPECT_EQ(dut.rejected_by()[static_cast<std::size_t>(Verdict::kNonFinite)], 1u);
}

TEST(LockstepInbox, CommandsForAnotherStepAndDuplicatesAreStale) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(5);
  dut.offer(0, Verdict::kAccepted, 4, forward(0.1));  // late, for the last step
  dut.offer(0, Verdict::kAccepted, 5, forward(0.2));
  dut.offer(0, Verdict::kAccepted, 5, forward(0.7));  // a second answer
  dut.offer(1, Verdict::kAccepted, 5, forward(0.3));
  std::vector<agents::BodyCommand> out(2);
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 0u);
  EXPECT_DOUBLE_EQ(out[0].linear_mps, 0.2);
  EXPECT_EQ(dut.stale(), 2u);
  // After collect the step is closed: a command for it is stale too.
  dut.offer(1, Verdict::kAccepted, 5, forward(0.3));
  EXPECT_EQ(dut.stale(), 3u);
}

TEST(LockstepInbox, ARealRobotsStandInIsNeitherWaitedForNorHeld) {
  LockstepInbox dut({true, false});
  dut.set_matches(0, 1, 1);
  std::atomic<bool> stop{false};
  EXPECT_TRUE(dut.missing_robots().empty());
  dut.expect(0);
  dut.offer(0, Verdict::kAccepted, 0, forward(0.3));
  std::vector<agents::BodyCommand> out(2);
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 0u);
  EXPECT_FALSE(out[1].held);
}

TEST(LockstepInbox, TheBeaconsVerdictIsWaitedForUntilItsDeadline) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  levyswarm_msgs::msg::BeaconStates got;
  auto start = Clock::now();
  EXPECT_FALSE(dut.wait_closed(3, Clock::now() + milliseconds(50), got, stop));
  EXPECT_GE(seconds_since(start), 0.05);
  levyswarm_msgs::msg::BeaconStates m;
  m.closed(true);
  m.closed_step(3);
  m.claims_accepted(2);
  dut.offer_beacons(m);
  EXPECT_TRUE(dut.has_beacons());
  EXPECT_TRUE(dut.wait_closed(3, Clock::now() + milliseconds(50), got, stop));
  EXPECT_EQ(got.claims_accepted(), 2u);
  start = Clock::now();
  EXPECT_FALSE(dut.wait_closed(4, Clock::now() + milliseconds(50), got, stop));
  EXPECT_GE(seconds_since(start), 0.05);
}

TEST(LockstepInbox, DiscoveryEndsWhenEveryRobotAndTheBeaconAreHere) {
  LockstepInbox dut({true, true});
  std::atomic<bool> stop{false};
  dut.set_matches(0, 1, 1);
  EXPECT_FALSE(dut.wait_discovery(milliseconds(50), stop));
  dut.set_matches(1, 1, 1);
  EXPECT_FALSE(dut.wait_discovery(milliseconds(50), stop));  // the beacon is still missing
  dut.offer_beacons(levyswarm_msgs::msg::BeaconStates{});
  EXPECT_TRUE(dut.wait_discovery(milliseconds(50), stop));
}

// Claims and their acks decide the result too: the barrier waits until the beacon reports a
// claim writer and an ack reader for every agent process, and patience restarts at each match.
TEST(LockstepInbox, DiscoveryWaitsUntilTheBeaconHearsEveryAgentBothWays) {
  LockstepInbox dut({true, true});
  std::atomic<bool> stop{false};
  match_both(dut);
  const auto two_agents = [] { return 2; };
  levyswarm_msgs::msg::BeaconStates b;
  dut.offer_beacons(b);
  EXPECT_FALSE(dut.wait_discovery(milliseconds(50), stop, two_agents));
  EXPECT_EQ(dut.beacon_pairs_missing(2), std::make_pair(2, 2));
  b.claim_writers(2);
  b.ack_readers(1);
  dut.offer_beacons(b);
  EXPECT_FALSE(dut.wait_discovery(milliseconds(50), stop, two_agents));
  EXPECT_EQ(dut.beacon_pairs_missing(2), std::make_pair(0, 1));
  // Another reader of the acks (a recorder) on top of the agents' is no harm.
  b.ack_readers(3);
  dut.offer_beacons(b);
  EXPECT_TRUE(dut.wait_discovery(milliseconds(50), stop, two_agents));
  EXPECT_TRUE(dut.wait_discovery(milliseconds(50), stop));  // no agents counted: as before
}

TEST(LockstepInbox, ANewBeaconMatchRestartsTheBarriersPatience) {
  LockstepInbox dut({true});
  std::atomic<bool> stop{false};
  dut.set_matches(0, 1, 1);
  levyswarm_msgs::msg::BeaconStates b;
  dut.offer_beacons(b);
  std::thread late([&] {
    std::this_thread::sleep_for(milliseconds(150));
    b.claim_writers(1);
    dut.offer_beacons(b);  // progress: the patience runs again from here
    std::this_thread::sleep_for(milliseconds(150));
    b.ack_readers(1);
    dut.offer_beacons(b);
  });
  const auto t0 = Clock::now();
  EXPECT_TRUE(dut.wait_discovery(milliseconds(250), stop, [] { return 1; }));
  EXPECT_GT(seconds_since(t0), 0.25);  // longer than one patience: it was restarted
  late.join();
}

using Kind = PeerChange::Kind;

// One control step in which only robot 0 answers (at once); returns how many were held.
uint64_t step_without_robot_1(LockstepInbox& dut, uint64_t k, Clock::duration deadline,
                              std::vector<agents::BodyCommand>& out) {
  std::atomic<bool> stop{false};
  dut.expect(k);
  dut.offer(0, Verdict::kAccepted, k, forward(0.1));
  return dut.collect(Clock::now() + deadline, milliseconds(5000), kNoResend, out, stop);
}

TEST(LockstepInbox, AMatchedRobotSilentForThreeStepsIsNoLongerWaitedFor) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::vector<agents::BodyCommand> out(2);
  for (uint64_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(dut.take_peer_changes().empty()) << "step " << k;
    const auto start = Clock::now();
    EXPECT_EQ(step_without_robot_1(dut, k, milliseconds(100), out), 1u);
    EXPECT_GE(seconds_since(start), 0.1) << "step " << k << " did not wait for robot 1";
  }
  const auto changes = dut.take_peer_changes();
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].robot, 1);
  EXPECT_EQ(changes[0].step, 2u);
  EXPECT_EQ(changes[0].kind, Kind::kSilent);
  // From now on it is held at once, every step, and named only once.
  for (uint64_t k = 3; k < 6; ++k) {
    const auto start = Clock::now();
    EXPECT_EQ(step_without_robot_1(dut, k, std::chrono::seconds(10), out), 1u);
    EXPECT_LT(seconds_since(start), 1.0) << "step " << k << " waited for a silent robot";
    EXPECT_TRUE(out[1].held);
  }
  EXPECT_TRUE(dut.take_peer_changes().empty());
}

TEST(LockstepInbox, ASilentRobotThatAnswersTheOpenStepIsWaitedForAgain) {
  LockstepInbox dut({true, true}, 1, 2);
  match_both(dut);
  std::vector<agents::BodyCommand> out(2);
  step_without_robot_1(dut, 0, milliseconds(50), out);
  step_without_robot_1(dut, 1, milliseconds(50), out);
  ASSERT_EQ(dut.take_peer_changes().size(), 1u);
  std::atomic<bool> stop{false};
  dut.expect(2);
  dut.offer(0, Verdict::kAccepted, 2, forward(0.1));
  dut.offer(1, Verdict::kAccepted, 2, forward(0.4));
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 0u);
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.4);
  const auto changes = dut.take_peer_changes();
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].kind, Kind::kAnswers);
  EXPECT_EQ(changes[0].step, 2u);
  // Waited for again: the next step without it lasts until the deadline.
  const auto start = Clock::now();
  EXPECT_EQ(step_without_robot_1(dut, 3, milliseconds(100), out), 1u);
  EXPECT_GE(seconds_since(start), 0.1);
}

TEST(LockstepInbox, MissesNotInARowNeverSilenceARobot) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  std::vector<agents::BodyCommand> out(2);
  for (uint64_t k = 0; k < 8; ++k) {
    if (k % 2 == 0) {
      step_without_robot_1(dut, k, milliseconds(20), out);
      continue;
    }
    dut.expect(k);
    dut.offer(0, Verdict::kAccepted, k, forward(0.1));
    dut.offer(1, Verdict::kAccepted, k, forward(0.1));
    dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop);
  }
  EXPECT_TRUE(dut.take_peer_changes().empty());
}

TEST(LockstepInbox, ASilentRobotWithANewCommandWriterIsWaitedForAgain) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::vector<agents::BodyCommand> out(2);
  for (uint64_t k = 0; k < 3; ++k) step_without_robot_1(dut, k, milliseconds(20), out);
  ASSERT_EQ(dut.take_peer_changes().size(), 1u);
  dut.set_cmd_matched(1, 2);  // the real agent beside a writer that never delivers
  const auto changes = dut.take_peer_changes();
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].kind, Kind::kRematched);
  const auto start = Clock::now();
  step_without_robot_1(dut, 3, milliseconds(100), out);
  EXPECT_GE(seconds_since(start), 0.1);
}

TEST(LockstepInbox, AStepWithADeadRobotEndsOnTheLastAnswerNotOnATimer) {
  LockstepInbox dut({true, true, true});
  match_both(dut);
  dut.set_matches(2, 1, 1);
  dut.set_cmd_matched(1, 0);
  std::atomic<bool> stop{false};
  dut.expect(0);
  std::thread answers([&] {
    std::this_thread::sleep_for(milliseconds(20));
    dut.offer(0, Verdict::kAccepted, 0, forward(0.1));
    dut.offer(2, Verdict::kAccepted, 0, forward(0.1));
  });
  std::vector<agents::BodyCommand> out(3);
  const auto start = Clock::now();
  // No resend for 5 s: only the last answer's wake-up can end the wait early.
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 1u);
  answers.join();
  EXPECT_LT(seconds_since(start), 1.0);
}

TEST(LockstepInbox, CommandsForAStepNeverOpenedAreForeign) {
  LockstepInbox dut({true, true}, 2);
  match_both(dut);
  dut.expect(4);
  dut.offer(0, Verdict::kAccepted, 6, forward(0.1));  // a step not opened yet
  dut.offer(0, Verdict::kAccepted, 3, forward(0.1));  // not a control step
  dut.offer(0, Verdict::kAccepted, 2, forward(0.1));  // a step over: stale
  EXPECT_EQ(dut.foreign(), 2u);
  EXPECT_EQ(dut.stale(), 1u);
}

TEST(LockstepInbox, ADifferentSecondAnswerIsConflictingAnIdenticalOneOnlyStale) {
  LockstepInbox dut({true, true});
  match_both(dut);
  dut.expect(2);
  dut.offer(0, Verdict::kAccepted, 2, forward(0.1));
  dut.offer(0, Verdict::kAccepted, 2, forward(0.1));  // the repeat a resent frame gets
  EXPECT_EQ(dut.conflicting(), 0u);
  dut.offer(0, Verdict::kAccepted, 2, forward(0.2));  // another brain's answer
  EXPECT_EQ(dut.conflicting(), 1u);
  EXPECT_EQ(dut.stale(), 2u);
}

}  // namespace
}  // namespace levyswarm::world_node
