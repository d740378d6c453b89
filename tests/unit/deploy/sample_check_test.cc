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
