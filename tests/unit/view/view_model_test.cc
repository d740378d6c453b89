#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "levyswarm_msgs/msg/Arena.h"
#include "levyswarm_msgs/msg/GroundTruth.h"
#include "levyswarm_msgs/msg/RobotState.h"
#include "levyswarm/view/view_model.h"

namespace levyswarm::view {
namespace {

template <class Msg>
std::string encode(const Msg& m) {
  std::vector<char> buf(1 << 16);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  m.serialize(cdr);
  return std::string(buf.data(), cdr.getSerializedDataLength());
}

TEST(ViewModel, DrawsBodiesWithTheirModesFromCdr) {
  ViewModel dut;
  levyswarm_msgs::msg::GroundTruth gt;
  gt.step(42);
  gt.time(1.344);
  gt.bodies().resize(2);
  gt.bodies()[0].id(0);
  gt.bodies()[0].x(1.5);
  gt.bodies()[0].y(2.25);
  gt.bodies()[0].yaw(0.5);
  gt.bodies()[1].id(1);
  gt.bodies()[1].x(3.0);
  dut.feed("levyswarm_msgs/msg/GroundTruth", encode(gt));
  levyswarm_msgs::msg::RobotState rs;
  rs.robot_id(1);
  rs.mode(2);
  dut.feed("levyswarm_msgs/msg/RobotState", encode(rs));
  const auto f = nlohmann::json::parse(dut.frame_json(3.5, true, "test"));
  EXPECT_EQ(f["type"], "frame");
  EXPECT_EQ(f["step"], 42);
  EXPECT_DOUBLE_EQ(f["t"].get<double>(), 1.344);
  ASSERT_EQ(f["robots"].size(), 2u);
  EXPECT_DOUBLE_EQ(f["robots"][0]["x"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(f["robots"][0]["y"].get<double>(), 2.25);
  EXPECT_EQ(f["robots"][0]["mode"], -1);  // no state heard yet
  EXPECT_EQ(f["robots"][1]["mode"], 2);
  EXPECT_EQ(f["robots"][1]["mode_name"], "potential field");
  EXPECT_DOUBLE_EQ(f["rtf"].get<double>(), 3.5);
}

TEST(ViewModel, SceneComesFromTheArena) {
  ViewModel dut;
  uint64_t v0 = 0, v1 = 0;
  EXPECT_EQ(nlohmann::json::parse(dut.scene_json(v0))["known"], false);
  levyswarm_msgs::msg::Arena a;
  a.width(20);
  a.height(10);
  levyswarm_msgs::msg::Obstacle o;
  o.shape(1);
  o.radius(0.7);
  a.obstacles().push_back(o);
  dut.feed("levyswarm_msgs/msg/Arena", encode(a));
  const auto s = nlohmann::json::parse(dut.scene_json(v1));
  EXPECT_GT(v1, v0);
  EXPECT_EQ(s["known"], true);
  EXPECT_DOUBLE_EQ(s["width"].get<double>(), 20.0);
  ASSERT_EQ(s["obstacles"].size(), 1u);
  EXPECT_EQ(s["obstacles"][0]["shape"], "cylinder");
}

TEST(ViewModel, APayloadThatDoesNotDecodeIsCountedAndChangesNothing) {
  ViewModel dut;
  const uint64_t before = dut.frame_version();
  dut.feed("levyswarm_msgs/msg/GroundTruth", std::string("\0\1\0\0\x05", 5));
  // A sequence length far past the payload.
  dut.feed("levyswarm_msgs/msg/GroundTruth",
           std::string("\0\1\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\xff\xff\xff\x7f", 24));
  EXPECT_EQ(dut.rejected(), 2u);
  EXPECT_EQ(dut.frame_version(), before);
  dut.feed("some_pkg/msg/Unknown", "whatever");  // ignored, not an error
  EXPECT_EQ(dut.rejected(), 2u);
}

}  // namespace
}  // namespace levyswarm::view
