#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "levyswarm_msgs/msg/Arena.h"
#include "levyswarm_msgs/msg/GroundTruth.h"
#include "levyswarm_msgs/msg/RobotState.h"
#include "levyswarm_msgs/msg/RunStatus.h"
#include "levyswarm/view/view_model.h"
#include "cdr_bytes.h"

namespace levyswarm::view {
namespace {

using test::encode;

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

// An arena as recorded before Arena.depth and Obstacle.height were added.
TEST(ViewModel, ReadsTheArenaOfOlderRecordings) {
  std::vector<char> buf(1 << 12);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  std_msgs::msg::Header header;
  header.frame_id("world");
  header.serialize(cdr);
  cdr << uint64_t{7} << 20.0 << 10.0 << 0.15 << 1.0 << 0.032 << 60.0;
  cdr << uint32_t{1} << uint8_t{0} << 10.0 << -0.05 << 0.0 << 10.1 << 0.05 << 0.0;  // a wall
  cdr << uint32_t{2};
  cdr << uint8_t{1} << 3.0 << 4.0 << 0.0 << 0.0 << 0.0 << 0.7;  // a cylinder
  cdr << uint8_t{0} << 6.0 << 5.0 << 0.3 << 0.5 << 0.25 << 0.0;  // a box
  ViewModel dut;
  dut.feed("levyswarm_msgs/msg/Arena", std::string(buf.data(), cdr.getSerializedDataLength()));
  EXPECT_EQ(dut.rejected(), 0u);
  const auto s = dut.snapshot().scene;
  ASSERT_TRUE(s.known);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.width_m, 20.0);
  EXPECT_DOUBLE_EQ(s.max_time_s, 60.0);
  EXPECT_DOUBLE_EQ(s.depth_m, 0.0);
  ASSERT_EQ(s.walls.size(), 1u);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius_m, 0.7);
  EXPECT_DOUBLE_EQ(s.obstacles[1].half_y_m, 0.25);
  EXPECT_DOUBLE_EQ(s.obstacles[1].height_m, 0.0);
  // Today's arena is read as it is, its 3D fields included.
  levyswarm_msgs::msg::Arena a;
  a.depth(10);
  a.obstacles().resize(1);
  a.obstacles()[0].height(1.5);
  dut.feed("levyswarm_msgs/msg/Arena", encode(a));
  EXPECT_DOUBLE_EQ(dut.snapshot().scene.depth_m, 10.0);
  EXPECT_DOUBLE_EQ(dut.snapshot().scene.obstacles[0].height_m, 1.5);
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

// One robot (id 5) at x along y = 1.
std::string truth_at(uint64_t step, double x) {
  levyswarm_msgs::msg::GroundTruth gt;
  gt.step(step);
  gt.time(0.032 * static_cast<double>(step));
  gt.bodies().resize(1);
  gt.bodies()[0].id(5);
  gt.bodies()[0].x(x);
  gt.bodies()[0].y(1.0);
  return encode(gt);
}

TEST(ViewModel, KeepsEveryRobotsTrailForAPageThatComesLate) {
  ViewModel dut;
  // 10 cm a step for 10 steps, then 1 mm steps that are too short for a new point.
  for (uint64_t k = 0; k < 10; ++k) dut.feed("levyswarm_msgs/msg/GroundTruth", truth_at(k, 0.1 * static_cast<double>(k)));
  for (uint64_t k = 10; k < 15; ++k)
    dut.feed("levyswarm_msgs/msg/GroundTruth", truth_at(k, 0.9 + 0.001 * static_cast<double>(k - 9)));
  const auto t = nlohmann::json::parse(dut.trails_json());
  EXPECT_EQ(t["type"], "trails");
  EXPECT_EQ(t["step"], 14);
  ASSERT_EQ(t["robots"]["5"].size(), 10u);
  EXPECT_DOUBLE_EQ(t["robots"]["5"][3][0].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(t["robots"]["5"][3][1].get<double>(), 1.0);
  // Bounded: the oldest points go.
  for (uint64_t k = 15; k < 15 + 2 * kTrailPoints; ++k)
    dut.feed("levyswarm_msgs/msg/GroundTruth", truth_at(k, 0.1 * static_cast<double>(k)));
  const auto full = nlohmann::json::parse(dut.trails_json());
  ASSERT_EQ(full["robots"]["5"].size(), kTrailPoints);
  EXPECT_NEAR(full["robots"]["5"].back()[0].get<double>(), 0.1 * static_cast<double>(14 + 2 * kTrailPoints), 1e-9);
  dut.reset();  // a recording played again
  EXPECT_TRUE(nlohmann::json::parse(dut.trails_json())["robots"].empty());
}

TEST(ViewModel, AFinishedRunHasNoRealTimeFactor) {
  ViewModel dut;
  dut.feed("levyswarm_msgs/msg/GroundTruth", truth_at(3, 1.0));
  levyswarm_msgs::msg::RunStatus st;
  st.phase(1);  // running
  dut.feed("levyswarm_msgs/msg/RunStatus", encode(st));
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(dut.frame_json(0.0, true, "x"))["rtf"].get<double>(), 0.0);
  for (const uint8_t ended : {uint8_t{2}, uint8_t{3}}) {  // finished, failed
    st.phase(ended);
    dut.feed("levyswarm_msgs/msg/RunStatus", encode(st));
    const auto f = nlohmann::json::parse(dut.frame_json(0.0, true, "x"));
    EXPECT_TRUE(f["rtf"].is_null()) << f.dump();
  }
}

}  // namespace
}  // namespace levyswarm::view
