#include "peer_notice.h"

#include <gtest/gtest.h>

namespace levyswarm::world_node {
namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(PeerNotice, ASilentRobotIsNamedWithTheLikelyCauses) {
  const std::string dut = peer_change_notice({3, 12, PeerChange::Kind::kSilent}, 3, 0.5);
  EXPECT_EQ(dut.rfind("robot 3: ", 0), 0u) << dut;
  EXPECT_TRUE(has(dut, "rt/robot_3/cmd_motion")) << dut;
  EXPECT_TRUE(has(dut, "3 steps in a row")) << dut;
  EXPECT_TRUE(has(dut, "0.5 s each")) << dut;
  EXPECT_TRUE(has(dut, "XCDR2") && has(dut, "QoS") && has(dut, "dead")) << dut;
  EXPECT_EQ(dut.find('\n'), std::string::npos);
}

TEST(PeerNotice, ARobotBackIsNamedWithItsStep) {
  EXPECT_EQ(peer_change_notice({7, 40, PeerChange::Kind::kAnswers}, 3, 5.0),
            "robot 7: answered again at step 40; waited for again");
  EXPECT_TRUE(has(peer_change_notice({7, 40, PeerChange::Kind::kRematched}, 3, 5.0),
                  "command writers changed"));
}

TEST(PeerNotice, AReliableReaderOfBestEffortSensorsIsToldWhatToAskFor) {
  EXPECT_EQ(incompatible_reader_notice(3, "rt/robot_3/sensors", 11, false, false),
            "robot 3: a reader of rt/robot_3/sensors asked for RELIABLE; sensors are BEST_EFFORT "
            "(it never matches: ask for best effort, volatile)");
  EXPECT_TRUE(has(incompatible_reader_notice(0, "rt/robot_0/sensors", 2, false, false),
                  "asked for TRANSIENT_LOCAL or stronger durability; sensors are VOLATILE"));
  EXPECT_TRUE(has(incompatible_reader_notice(0, "t", 4, false, false), "an incompatible DEADLINE"));
  EXPECT_EQ(qos_policy_name(99), "QoS policy 99");
}

TEST(PeerNotice, ACompleteRunHasNoReason) {
  EXPECT_EQ(incomplete_reason({}), "");
}

TEST(PeerNotice, TheReasonNamesEveryLoss) {
  RunLosses l;
  l.held = 12;
  l.held_ids = {3};
  EXPECT_EQ(incomplete_reason(l),
            "12 commands missing, their robots held still (robot 3: silent, stopped, killed or late)");
  l.held_ids = {3, 5};
  l.rejected = 2;
  l.foreign = 4;
  l.conflicting = 1;
  const std::string dut = incomplete_reason(l);
  EXPECT_TRUE(has(dut, "(robots 3, 5: ")) << dut;
  EXPECT_TRUE(has(dut, "; 2 commands refused")) << dut;
  EXPECT_TRUE(has(dut, "; 4 commands for steps this run never opened")) << dut;
  EXPECT_TRUE(has(dut, "; 1 answers differing")) << dut;
  l = {};
  l.other_run = 3;
  EXPECT_EQ(incomplete_reason(l),
            "3 commands from a brain of another run on this domain (another seed or flags), never used");
  l = {};
  l.late_claims = 2;
  EXPECT_EQ(incomplete_reason(l), "2 claims reached the beacon after their step was judged (delayed or "
                                  "cut off on the way), never used");
  l = {};
  l.foreign = 1;
  EXPECT_TRUE(has(incomplete_reason(l), "another run on this domain")) << incomplete_reason(l);
}

}  // namespace
}  // namespace levyswarm::world_node
