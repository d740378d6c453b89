#include "levyswarm/bus/sample_check.h"
#include "levyswarm/bus/run_status.h"
#include "levyswarm/bus/topics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace levyswarm::bus {
namespace {

constexpr int64_t kDt = 32000000;  // 32 ms

geometry_msgs::msg::TwistStamped command(int32_t sec, uint32_t ns, double v, double w) {
  geometry_msgs::msg::TwistStamped m;
  m.header().stamp().sec(sec);
  m.header().stamp().nanosec(ns);
  m.twist().linear().x(v);
  m.twist().angular().z(w);
  return m;
}

TEST(SampleCheck, AcceptsACommandOfAWholeStep) {
  uint64_t step = 0;
  EXPECT_EQ(check_command(command(3, 200000000, 0.5, -1.0), kDt, step), CommandVerdict::kAccepted);
  EXPECT_EQ(step, 100u);  // 3.2 s / 32 ms
}

TEST(SampleCheck, RejectsNonFiniteHugeAndMisStamped) {
  uint64_t step = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_command(command(3, 200000000, nan, 0), kDt, step), CommandVerdict::kNonFinite);
  EXPECT_EQ(check_command(command(3, 200000000, 0, -inf), kDt, step), CommandVerdict::kNonFinite);
  EXPECT_EQ(check_command(command(3, 200000000, 1e300, 0), kDt, step), CommandVerdict::kOutOfRange);
  EXPECT_EQ(check_command(command(3, 200000000, 0, 101), kDt, step), CommandVerdict::kOutOfRange);
  EXPECT_EQ(step, 100u);  // a bad value still says which step it answers
  step = 7;
  EXPECT_EQ(check_command(command(3, 200000001, 0, 0), kDt, step), CommandVerdict::kBadStamp);
  EXPECT_EQ(check_command(command(-1, 0, 0, 0), kDt, step), CommandVerdict::kBadStamp);
  EXPECT_EQ(check_command(command(0, 1000000000, 0, 0), kDt, step), CommandVerdict::kBadStamp);
  EXPECT_EQ(check_command(command(0, 0, 0, 0), 0, step), CommandVerdict::kBadStamp);
  EXPECT_EQ(step, 7u);  // untouched on a bad stamp
  auto vertical = command(0, 0, 0, 0);
  vertical.twist().linear().z(nan);
  EXPECT_EQ(check_command(vertical, kDt, step), CommandVerdict::kNonFinite);
}

levyswarm_msgs::msg::Sensors frame() {
  levyswarm_msgs::msg::Sensors m;
  m.dt(0.032);
  m.ir_max_range(0.4);
  m.ir_ranges({0.4, 0.1, 0.4, 0.4, 0.0, 0.4});
  m.clearance_below(1e9);
  m.clearance_above(1e9);
  return m;
}

TEST(SampleCheck, SensorFramesMustBeFiniteAndInRange) {
  EXPECT_TRUE(check_sensors(frame()));
  auto m = frame();
  m.ir_ranges()[1] = std::nan("");
  EXPECT_FALSE(check_sensors(m));
  m = frame();
  m.ir_ranges()[1] = 0.41;  // beyond the sensor's range
  EXPECT_FALSE(check_sensors(m));
  m = frame();
  m.dt(0);
  EXPECT_FALSE(check_sensors(m));
  m = frame();
  m.ir_ranges().resize(kMaxIrSensors + 1, 0.1);
  EXPECT_FALSE(check_sensors(m));
  m = frame();
  m.neighbours().resize(1);
  m.neighbours()[0].range(-1);
  EXPECT_FALSE(check_sensors(m));
  m = frame();
  m.beacons().resize(1);
  m.beacons()[0].bearing(std::numeric_limits<double>::infinity());
  EXPECT_FALSE(check_sensors(m));
}

TEST(RobotGroups, RobotsAreCutIntoGroupsTheLastOneShorter) {
  EXPECT_EQ(robot_groups(10, 4), (std::vector<RobotGroup>{{0, 3}, {4, 7}, {8, 9}}));
  EXPECT_EQ(robot_groups(3, 1), (std::vector<RobotGroup>{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_EQ(robot_groups(3, 100), (std::vector<RobotGroup>{{0, 2}}));
  EXPECT_TRUE(robot_groups(0, 4).empty());
  EXPECT_EQ(group_sensors_topic({8, 9}), "rt/swarm/robots_8_9/sensors");
  EXPECT_EQ(group_cmd_motion_topic({0, 29}), "rt/swarm/robots_0_29/cmd_motion");
}

TEST(RobotGroups, AGroupsSampleMustPairEachIdWithAnEntryOfItsGroup) {
  const RobotGroup g{4, 7};
  EXPECT_TRUE(check_group_ids({4, 5, 6, 7}, 4, g));
  EXPECT_TRUE(check_group_ids({6}, 1, g));  // a resend of one silent robot's frame
  EXPECT_TRUE(check_group_ids({}, 0, g));
  EXPECT_FALSE(check_group_ids({4, 5}, 3, g));  // an entry with no id
  EXPECT_FALSE(check_group_ids({4, 5, 6}, 2, g));
  EXPECT_FALSE(check_group_ids({3}, 1, g));      // another group's robot
  EXPECT_FALSE(check_group_ids({8}, 1, g));
  EXPECT_FALSE(check_group_ids({-1}, 1, g));
  // A robot twice: a resent frame's repeated answer and the next step's, in one sample.
  EXPECT_TRUE(check_group_ids({5, 5}, 2, g));
  EXPECT_FALSE(check_group_ids({5}, 1, {7, 4}));  // no such group
}

TEST(RunUserData, ARunHashSurvivesTheParticipantsUserData) {
  const auto data = run_user_data(0x0123456789abcdefull);
  EXPECT_EQ(std::string(data.begin(), data.end()), "levyswarm-run 0123456789abcdef");
  EXPECT_EQ(run_hash_of(data), 0x0123456789abcdefull);
  EXPECT_EQ(run_hash_of(run_user_data(0)), 0u);
}

TEST(RunUserData, AnotherProgramsUserDataNamesNoRun) {
  EXPECT_FALSE(run_hash_of({}));
  const std::string ros = "enclave=/;";
  EXPECT_FALSE(run_hash_of(std::vector<uint8_t>(ros.begin(), ros.end())));
  auto bad = run_user_data(1);
  bad.back() = 'g';
  EXPECT_FALSE(run_hash_of(bad));
  bad.pop_back();
  EXPECT_FALSE(run_hash_of(bad));
}

levyswarm_msgs::msg::RunStatus status(uint64_t hash, RunPhase phase) {
  levyswarm_msgs::msg::RunStatus s;
  s.config_hash(hash);
  s.phase(static_cast<uint8_t>(phase));
  return s;
}

TEST(RunStatus, AnotherConfigurationBeforeOurWorldIsAnError) {
  bool own = false;
  const auto v = judge_statuses({status(2, RunPhase::kRunning)}, 1, own);
  EXPECT_FALSE(v.error.empty());
  EXPECT_TRUE(v.ends_run);
  EXPECT_FALSE(own);
}

TEST(RunStatus, AnotherRunsWorldAfterOursIsIgnored) {
  bool own = false;
  // Arriving together, ours second: still ours first.
  auto v = judge_statuses({status(2, RunPhase::kWaiting), status(1, RunPhase::kRunning)}, 1, own);
  EXPECT_TRUE(own);
  EXPECT_TRUE(v.error.empty());
  EXPECT_FALSE(v.ends_run);
  v = judge_statuses({status(2, RunPhase::kFinished)}, 1, own);
  EXPECT_TRUE(v.error.empty());
  EXPECT_FALSE(v.ends_run);  // another run finishing ends nothing here
  v = judge_statuses({status(1, RunPhase::kFinished)}, 1, own);
  EXPECT_TRUE(v.ends_run);
}

}  // namespace
}  // namespace levyswarm::bus

namespace levyswarm::bus {
namespace {

TEST(ParticipantNames, AnAgentsNameSaysWhichRobotsItHosts) {
  EXPECT_EQ(agent_participant_name(3, 3), "agent_3");
  EXPECT_EQ(agent_participant_name(0, 49), "agent_0-49");
  EXPECT_EQ(agent_robots_of(agent_participant_name(3, 3)), (std::pair<int32_t, int32_t>{3, 3}));
  EXPECT_EQ(agent_robots_of(agent_participant_name(10, 19)), (std::pair<int32_t, int32_t>{10, 19}));
  for (const char* other : {"world", "beacon", "agent_", "agent_x", "agent_3-", "agent_5-2", "agent_-1",
                            "agent_3-4x", "agent_3x", "bridge_3", "xagent_3"})
    EXPECT_FALSE(agent_robots_of(other)) << other;
}

TEST(ParticipantNames, EveryRoleHasItsOwnNameAndId) {
  EXPECT_EQ(identity_of(Role::kWorld).name, "world");
  EXPECT_EQ(identity_of(Role::kWorld).participant_id, kWorldParticipantId);
  EXPECT_EQ(identity_of(Role::kBeacon).participant_id, kBeaconParticipantId);
  const auto agent = identity_of(Role::kAgent, 20, 29);
  EXPECT_EQ(agent.name, "agent_20-29");
  EXPECT_EQ(agent.participant_id, kFirstAgentParticipantId + 20);
  EXPECT_EQ(agent_robots_of(agent.name), (std::pair<int32_t, int32_t>{20, 29}));
  EXPECT_EQ(identity_of(Role::kBridge, 3).name, "bridge_3");
  EXPECT_EQ(identity_of(Role::kBridge, 3).participant_id, kLastBridgeParticipantId - 3);
  // Never into the agents' ids (counting up from kFirstAgentParticipantId).
  EXPECT_EQ(identity_of(Role::kBridge, 500).participant_id, kFirstAgentParticipantId - 1);
  EXPECT_FALSE(agent_robots_of(identity_of(Role::kBridge, 3).name));
}

}  // namespace
}  // namespace levyswarm::bus
