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

const auto kNoResend = [](uint64_t, const std::vector<int>&) {};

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
              [&](uint64_t step, const std::vector<int>& silent) {
                EXPECT_EQ(step, 7u);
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
                                    [&](uint64_t, const std::vector<int>&) {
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

// An actuation delay of d keeps d + 1 steps open: the answers to later ones that come early are
// kept, and the steps are collected oldest first.
TEST(LockstepInbox, WithAWindowAnswersToLaterOpenStepsAreKeptAndCollectedInOrder) {
  LockstepInbox dut({true, true}, 2, kSilentAfterMisses, 3);
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(0);
  dut.expect(2);
  dut.offer(0, Verdict::kAccepted, 2, forward(0.2));  // ahead of step 0's
  dut.offer(1, Verdict::kAccepted, 2, forward(0.4));
  dut.offer(0, Verdict::kAccepted, 0, forward(0.1));
  dut.offer(1, Verdict::kAccepted, 0, forward(0.3));
  dut.offer(0, Verdict::kAccepted, 4, forward(0.9));  // not opened yet
  EXPECT_EQ(dut.foreign(), 1u);
  std::vector<agents::BodyCommand> out(2);
  const auto start = Clock::now();
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 0u);
  EXPECT_DOUBLE_EQ(out[0].linear_mps, 0.1);
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.3);
  dut.expect(4);
  dut.expect(6);  // three open: 2, 4, 6
  EXPECT_THROW(dut.expect(8), std::logic_error) << "a fourth step in a window of three";
  EXPECT_EQ(dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(5000), kNoResend, out, stop), 0u);
  EXPECT_DOUBLE_EQ(out[0].linear_mps, 0.2);
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.4);
  EXPECT_LT(seconds_since(start), 1.0);
  // Step 4 is next: robot 1 never answers it and is held at its deadline.
  dut.offer(0, Verdict::kAccepted, 4, forward(0.5));
  EXPECT_EQ(dut.collect(Clock::now() + milliseconds(50), milliseconds(5000), kNoResend, out, stop), 1u);
  EXPECT_DOUBLE_EQ(out[0].linear_mps, 0.5);
  EXPECT_TRUE(out[1].held);
  dut.offer(1, Verdict::kAccepted, 4, forward(0.5));  // too late: stale
  EXPECT_EQ(dut.stale(), 1u);
}

// A lost frame of a later step is sent again while an earlier one is still collected, so that
// its answer is in by the time the world needs it.
TEST(LockstepInbox, ALaterOpenStepsSilentRobotIsResentWhileAnEarlierOneIsCollected) {
  LockstepInbox dut({true, true}, 1, kSilentAfterMisses, 2);
  match_both(dut);
  std::atomic<bool> stop{false};
  dut.expect(0);
  dut.expect(1);
  dut.offer(0, Verdict::kAccepted, 0, forward(0.1));
  dut.offer(0, Verdict::kAccepted, 1, forward(0.1));
  dut.offer(1, Verdict::kAccepted, 1, forward(0.2));  // robot 1 answered 1 but not yet 0
  std::vector<std::pair<uint64_t, int>> resent;
  std::vector<agents::BodyCommand> out(2);
  dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(20),
              [&](uint64_t step, const std::vector<int>& robots) {
                for (int r : robots) resent.emplace_back(step, r);
                dut.offer(1, Verdict::kAccepted, step, forward(0.3));
              },
              out, stop);
  EXPECT_EQ(resent, (std::vector<std::pair<uint64_t, int>>{{0, 1}}));
  EXPECT_DOUBLE_EQ(out[1].linear_mps, 0.3);
  // Now step 1 is the oldest, step 2 opens; robot 0 is silent in 2 only, robot 1 in both.
  dut.expect(2);
  dut.set_cmd_matched(1, 0);  // robot 1 gone: never waited for
  resent.clear();
  const auto start = Clock::now();
  std::thread late([&] {
    std::this_thread::sleep_for(milliseconds(120));
    dut.offer(0, Verdict::kAccepted, 2, forward(0.4));
  });
  dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(20),
              [&](uint64_t step, const std::vector<int>& robots) {
                for (int r : robots) resent.emplace_back(step, r);
              },
              out, stop);
  EXPECT_LT(seconds_since(start), 0.1) << "step 1 was complete: collect returned at once";
  late.join();
  EXPECT_TRUE(resent.empty()) << "step 2's frames are not yet overdue";
}

TEST(LockstepInbox, TheRoundTripIsSmoothedAndBoundsTheResendWait) {
  RoundTrip r;
  EXPECT_FALSE(r.measured());
  EXPECT_EQ(r.resend_after(milliseconds(50)), milliseconds(50));
  for (int i = 0; i < 20; ++i) r.sample(milliseconds(100));
  EXPECT_NEAR(r.smoothed_ms(), 100.0, 1e-6);
  // srtt + 4 rttvar: the deviation decays toward 0, so the wait nears the round trip itself.
  const auto wait = r.resend_after(milliseconds(50));
  EXPECT_GE(wait, milliseconds(100));
  EXPECT_LT(wait, milliseconds(110));
  EXPECT_EQ(r.resend_after(milliseconds(300)), milliseconds(300));  // never below the floor
  for (int i = 0; i < 20; ++i) r.sample(std::chrono::seconds(5));
  EXPECT_EQ(r.resend_after(milliseconds(50)), std::chrono::seconds(1));  // at most 1 s
  // A jittery link waits longer than a steady one of the same mean.
  RoundTrip steady, jittery;
  for (int i = 0; i < 40; ++i) {
    steady.sample(milliseconds(40));
    jittery.sample(milliseconds(i % 2 ? 20 : 60));
  }
  EXPECT_GT(jittery.resend_after(milliseconds(1)), steady.resend_after(milliseconds(1)) + milliseconds(20));
}

// The first resend follows the robot's measured answer time, not the fixed floor: a robot whose
// answers take 60 ms gets no resend at the floor's 10 ms once timed. Its first answer is timed
// although its frame was resent (from the first send), or a robot slower than the floor would
// never be timed.
TEST(LockstepInbox, ARobotsFirstResendWaitsForItsMeasuredRoundTrip) {
  LockstepInbox dut({true, true});
  match_both(dut);
  std::atomic<bool> stop{false};
  std::vector<agents::BodyCommand> out(2);
  for (uint64_t k = 0; k < 6; ++k) {
    dut.expect(k);
    dut.offer(0, Verdict::kAccepted, k, forward(0.1));
    std::thread slow([&] {
      std::this_thread::sleep_for(milliseconds(60));
      dut.offer(1, Verdict::kAccepted, k, forward(0.1));
    });
    int resends = 0;
    dut.collect(Clock::now() + std::chrono::seconds(10), milliseconds(10),
                [&](uint64_t, const std::vector<int>&) { ++resends; }, out, stop);
    slow.join();
    // The first step has no measurement yet: resent at the floor.
    if (k == 0) { EXPECT_GE(resends, 1); }
    if (k >= 1) { EXPECT_EQ(resends, 0) << "step " << k << " resent before the measured round trip"; }
  }
  EXPECT_GT(dut.median_round_trip_ms(), 1.0);  // robot 0 at once, robot 1 at about 60 ms
}

}  // namespace
}  // namespace levyswarm::world_node
