#include "levyswarm/codec/codec.h"

#include <gtest/gtest.h>

#include "levyswarm/bus/sample_check.h"
#include "levyswarm/bus/sim_time.h"

namespace levyswarm::codec {
namespace {

// Every field set to a value no default has, so a field the codec forgets shows.
agents::SensorFrame full_frame() {
  agents::SensorFrame f;
  f.step = 123456789012ull;
  f.time_s = 3950.617283840;  // whole nanoseconds: the stamp carries it exactly
  f.dt_s = 0.064;
  f.ir_ranges_m = {0.01, 0.05, 0.2, 0.0, 0.125, 0.19};
  f.ir_max_range_m = 0.2;
  f.neighbours = {{7, 1.25, -0.5, 0.25}, {-1, 2.5, 3.0, -0.125}};
  f.beacons = {{3, 0.75, 1.5, -0.25, false}, {11, 4.0, -2.0, 0.5, true}};
  f.clearance_below_m = 1.5;
  f.clearance_above_m = 8.25;
  return f;
}

void expect_same(const agents::SensorFrame& a, const agents::SensorFrame& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.dt_s, b.dt_s);
  EXPECT_EQ(a.ir_ranges_m, b.ir_ranges_m);
  EXPECT_EQ(a.ir_max_range_m, b.ir_max_range_m);
  ASSERT_EQ(a.neighbours.size(), b.neighbours.size());
  for (std::size_t i = 0; i < a.neighbours.size(); ++i) {
    EXPECT_EQ(a.neighbours[i].id, b.neighbours[i].id);
    EXPECT_EQ(a.neighbours[i].range_m, b.neighbours[i].range_m);
    EXPECT_EQ(a.neighbours[i].bearing_rad, b.neighbours[i].bearing_rad);
    EXPECT_EQ(a.neighbours[i].elevation_rad, b.neighbours[i].elevation_rad);
  }
  ASSERT_EQ(a.beacons.size(), b.beacons.size());
  for (std::size_t i = 0; i < a.beacons.size(); ++i) {
    EXPECT_EQ(a.beacons[i].target_id, b.beacons[i].target_id);
    EXPECT_EQ(a.beacons[i].range_m, b.beacons[i].range_m);
    EXPECT_EQ(a.beacons[i].bearing_rad, b.beacons[i].bearing_rad);
    EXPECT_EQ(a.beacons[i].elevation_rad, b.beacons[i].elevation_rad);
    EXPECT_EQ(a.beacons[i].repelling, b.beacons[i].repelling);
  }
  EXPECT_EQ(a.clearance_below_m, b.clearance_below_m);
  EXPECT_EQ(a.clearance_above_m, b.clearance_above_m);
}

TEST(Codec, SensorFrameRoundTripsEveryField) {
  const agents::SensorFrame in = full_frame();
  levyswarm_msgs::msg::Sensors m;
  to_msg(in, bus::to_stamp(in.time_s), "robot_7", m);
  EXPECT_EQ(m.header().frame_id(), "robot_7");
  EXPECT_EQ(bus::stamp_ns(m.header().stamp()), 3950617283840ll);
  EXPECT_TRUE(bus::check_sensors(m));
  agents::SensorFrame out;
  from_msg(m, out);
  expect_same(in, out);
}

TEST(Codec, DecodingReusesTheFrameWithoutKeepingOldEntries) {
  levyswarm_msgs::msg::Sensors m;
  agents::SensorFrame out = full_frame();
  agents::SensorFrame small;
  small.ir_ranges_m = {0.1};
  small.dt_s = 0.032;
  to_msg(small, bus::to_stamp(0.0), "robot_0", m);
  from_msg(m, out);
  expect_same(small, out);
}

TEST(Codec, EncodingReusesTheMessageWithoutKeepingOldEntries) {
  levyswarm_msgs::msg::Sensors m;
  to_msg(full_frame(), bus::to_stamp(1.0), "robot_1", m);
  agents::SensorFrame empty;
  empty.dt_s = 0.032;
  to_msg(empty, bus::to_stamp(2.0), "robot_1", m);
  EXPECT_TRUE(m.neighbours().empty());
  EXPECT_TRUE(m.beacons().empty());
  EXPECT_TRUE(m.ir_ranges().empty());
}

TEST(Codec, BodyCommandRoundTripsEveryFieldButHeld) {
  agents::BodyCommand in;
  in.linear_mps = 0.125;
  in.angular_radps = -2.5;
  in.vertical_mps = 0.0625;
  in.held = true;  // never on the wire: a held command is one that did not arrive
  geometry_msgs::msg::TwistStamped m;
  to_msg(in, bus::step_stamp(42, 0.032), "robot_3", m);
  EXPECT_EQ(m.header().frame_id(), "robot_3");
  uint64_t k = 0;
  EXPECT_EQ(bus::check_command(m, 32000000, k), bus::CommandVerdict::kAccepted);
  EXPECT_EQ(k, 42u);
  const agents::BodyCommand out = from_msg(m);
  EXPECT_EQ(out.linear_mps, in.linear_mps);
  EXPECT_EQ(out.angular_radps, in.angular_radps);
  EXPECT_EQ(out.vertical_mps, in.vertical_mps);
  EXPECT_FALSE(out.held);
}

TEST(Codec, ABrainsAnswerIsABodyCommand) {
  agents::MotionCommand c;
  c.linear_mps = 0.1;
  c.claim_target = 4;  // claims travel on rt/swarm/claims, not with the command
  geometry_msgs::msg::TwistStamped m;
  to_msg(c, bus::step_stamp(1, 0.032), "robot_0", m);
  EXPECT_EQ(from_msg(m).linear_mps, 0.1);
}

}  // namespace
}  // namespace levyswarm::codec
