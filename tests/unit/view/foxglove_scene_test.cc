#include <cmath>
#include <vector>


#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "levyswarm_msgs/msg/Arena.h"
#include "levyswarm_msgs/msg/BeaconStates.h"
#include "levyswarm_msgs/msg/GroundTruth.h"
#include "levyswarm_msgs/msg/RobotState.h"
#include "levyswarm/view/foxglove_scene.h"
#include "cdr_bytes.h"

namespace levyswarm::view::foxglove {
namespace {

using nlohmann::json;

using test::encode;

levyswarm_msgs::msg::Arena arena(double depth) {
  levyswarm_msgs::msg::Arena a;
  a.width(10);
  a.height(8);
  a.robot_radius(0.15);
  a.depth(depth);
  levyswarm_msgs::msg::Obstacle box;
  box.shape(0);
  box.x(2);
  box.y(3);
  box.half_x(0.5);
  box.half_y(0.25);
  box.height(1.5);
  levyswarm_msgs::msg::Obstacle cyl;
  cyl.shape(1);
  cyl.x(6);
  cyl.y(4);
  cyl.radius(0.4);
  cyl.height(2.0);
  a.obstacles({box, cyl});
  a.walls({box});
  return a;
}

levyswarm_msgs::msg::GroundTruth truth(uint64_t step, double yaw, double z) {
  levyswarm_msgs::msg::GroundTruth g;
  g.step(step);
  g.time(static_cast<double>(step) * 0.032);
  g.bodies().resize(2);
  for (int i = 0; i < 2; ++i) {
    g.bodies()[i].id(i);
    g.bodies()[i].x(1.0 + i + 0.01 * static_cast<double>(step));
    g.bodies()[i].y(2.0);
    g.bodies()[i].z(z);
    g.bodies()[i].yaw(yaw);
  }
  return g;
}

levyswarm_msgs::msg::BeaconStates beacons() {
  levyswarm_msgs::msg::BeaconStates b;
  b.targets().resize(2);
  b.targets()[0].id(0);
  b.targets()[0].x(4);
  b.targets()[0].y(5);
  b.targets()[0].found(true);
  b.targets()[0].found_by(1);
  b.targets()[0].repel_radius(2.0);
  b.targets()[1].id(1);
  b.targets()[1].x(7);
  b.targets()[1].found(false);
  b.targets()[1].found_by(-1);
  b.targets()[1].repel_radius(2.0);
  return b;
}

const json* find_entity(const json& update, const std::string& id) {
  for (const auto& e : update["entities"])
    if (e["id"] == id) return &e;
  return nullptr;
}

double yaw_of(const json& q) {
  const double x = q["x"], y = q["y"], z = q["z"], w = q["w"];
  return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

struct Collected {
  std::vector<SceneStream::Out> out;
  SceneStream dut{[this](const SceneStream::Out& o) { out.push_back(o); }};
  std::vector<json> scenes() const {
    std::vector<json> s;
    for (const auto& o : out)
      if (o.scene) s.push_back(json::parse(o.json));
    return s;
  }
};

TEST(FoxgloveScene, TransformsPerGroundTruthEntitiesOnceTheArenaIsKnownAndWhenTheyChange) {
  Collected c;
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 32000000, encode(truth(1, 0, 0)));
  ASSERT_EQ(c.out.size(), 2u);  // no scene before the arena, the transforms regardless
  EXPECT_FALSE(c.out[0].scene || c.out[1].scene);
  c.out.clear();
  c.dut.feed("levyswarm_msgs/msg/Arena", 0, encode(arena(0)));
  c.dut.feed("levyswarm_msgs/msg/BeaconStates", 32000000, encode(beacons()));
  EXPECT_TRUE(c.out.empty());  // only a ground truth emits
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 64000000, encode(truth(2, 0, 0)));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 96000000, encode(truth(3, 0.7, 0)));
  // Step 2: two transforms, then every entity; step 3: the transforms only (nothing else changed).
  ASSERT_EQ(c.out.size(), 2u + 1 + 2);
  EXPECT_FALSE(c.out[0].scene);
  EXPECT_TRUE(c.out[2].scene);
  EXPECT_FALSE(c.out[3].scene || c.out[4].scene);
  const auto scene = json::parse(c.out[2].json);
  EXPECT_NE(find_entity(scene, "arena"), nullptr);
  EXPECT_NE(find_entity(scene, "target_0"), nullptr);
  const json* r1 = find_entity(scene, "robot_1");
  ASSERT_NE(r1, nullptr);
  EXPECT_EQ((*r1)["timestamp"]["sec"], 0);
  EXPECT_EQ((*r1)["timestamp"]["nsec"], 64000000);
  // In its own frame, which the transforms move.
  EXPECT_EQ((*r1)["frame_id"], "robot_1");
  EXPECT_EQ((*r1)["frame_locked"], true);
  EXPECT_DOUBLE_EQ((*r1)["cylinders"][0]["pose"]["position"]["x"].get<double>(), 0.0);
  const auto tf = json::parse(c.out.back().json);
  EXPECT_EQ(tf["timestamp"]["nsec"], 96000000);
  EXPECT_EQ(tf["parent_frame_id"], "world");
  EXPECT_EQ(tf["child_frame_id"], "robot_1");
  EXPECT_NEAR(tf["translation"]["x"].get<double>(), 2.03, 1e-12);
  EXPECT_DOUBLE_EQ(tf["translation"]["y"].get<double>(), 2.0);
  EXPECT_NEAR(yaw_of(tf["rotation"]), 0.7, 1e-5);
}

TEST(FoxgloveScene, ARobotAgainWhenItsModeChanges) {
  Collected c;
  c.dut.feed("levyswarm_msgs/msg/Arena", 0, encode(arena(0)));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 0, encode(truth(0, 0, 0)));
  levyswarm_msgs::msg::RobotState rs;
  rs.robot_id(1);
  rs.mode(3);
  c.dut.feed("levyswarm_msgs/msg/RobotState", 0, encode(rs));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 32000000, encode(truth(1, 0, 0)));
  const auto s = c.scenes();
  ASSERT_EQ(s.size(), 2u);
  ASSERT_EQ(s[1]["entities"].size(), 1u);
  EXPECT_EQ(s[1]["entities"][0]["id"], "robot_1");
  EXPECT_EQ(s[1]["entities"][0]["metadata"][0]["value"], "catching target");
}

TEST(FoxgloveScene, ArenaAgainEverySimulatedSecondAndWhenItChanges) {
  Collected c;
  c.dut.feed("levyswarm_msgs/msg/Arena", 0, encode(arena(0)));
  for (uint64_t k = 0; k <= 40; ++k)
    c.dut.feed("levyswarm_msgs/msg/GroundTruth", static_cast<int64_t>(k) * 32000000, encode(truth(k, 0, 0)));
  int with_arena = 0;
  for (const auto& s : c.scenes()) with_arena += find_entity(s, "arena") ? 1 : 0;
  EXPECT_EQ(with_arena, 2);  // t = 0 and t = 1.024 s
  EXPECT_EQ(c.scenes().size(), 2u);
  EXPECT_NE(find_entity(c.scenes().back(), "robot_0"), nullptr);  // every robot with the arena
  c.dut.feed("levyswarm_msgs/msg/Arena", 0, encode(arena(0)));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 41 * 32000000, encode(truth(41, 0, 0)));
  EXPECT_NE(find_entity(c.scenes().back(), "arena"), nullptr);
  int64_t t = 0;
  const auto now = json::parse(c.dut.current(t));
  EXPECT_EQ(t, 41 * 32000000);
  EXPECT_NE(find_entity(now, "arena"), nullptr);
  EXPECT_NE(find_entity(now, "robot_0"), nullptr);
}

TEST(FoxgloveScene, TargetsAgainWhenOneIsFound) {
  Collected c;
  c.dut.feed("levyswarm_msgs/msg/Arena", 0, encode(arena(0)));
  auto b = beacons();
  b.targets()[1].found(false);
  c.dut.feed("levyswarm_msgs/msg/BeaconStates", 0, encode(b));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 0, encode(truth(0, 0, 0)));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 32000000, encode(truth(1, 0, 0)));
  b.targets()[1].found(true);
  b.targets()[1].found_by(0);
  c.dut.feed("levyswarm_msgs/msg/BeaconStates", 32000000, encode(b));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 64000000, encode(truth(2, 0, 0)));
  const auto s = c.scenes();
  ASSERT_EQ(s.size(), 2u);  // step 1 changed nothing
  const json* t1 = find_entity(s[1], "target_1");
  ASSERT_NE(t1, nullptr);
  EXPECT_EQ((*t1)["metadata"][0]["value"], "true");
  EXPECT_EQ(find_entity(s[1], "arena"), nullptr);
  EXPECT_EQ(find_entity(s[1], "robot_0"), nullptr);
}

TEST(FoxgloveScene, PlanarTargetsAndPheromoneDiscs) {
  Collected c;
  c.dut.feed("levyswarm_msgs/msg/Arena", 0, encode(arena(0)));
  c.dut.feed("levyswarm_msgs/msg/BeaconStates", 0, encode(beacons()));
  levyswarm_msgs::msg::RobotState rs;
  rs.robot_id(0);
  rs.mode(2);
  c.dut.feed("levyswarm_msgs/msg/RobotState", 0, encode(rs));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 0, encode(truth(0, 0, 0)));
  const auto s = c.scenes().at(0);
  const json* found = find_entity(s, "target_0");
  const json* unfound = find_entity(s, "target_1");
  ASSERT_TRUE(found && unfound);
  EXPECT_GT((*found)["spheres"][0]["color"]["g"].get<double>(), (*found)["spheres"][0]["color"]["r"].get<double>());
  EXPECT_GT((*unfound)["spheres"][0]["color"]["r"].get<double>(), (*unfound)["spheres"][0]["color"]["g"].get<double>());
  ASSERT_EQ((*found)["cylinders"].size(), 1u);  // the disc of the repel radius
  EXPECT_DOUBLE_EQ((*found)["cylinders"][0]["size"]["x"].get<double>(), 4.0);
  EXPECT_TRUE((*unfound)["cylinders"].empty());
  const json* arena_e = find_entity(s, "arena");
  ASSERT_NE(arena_e, nullptr);
  // Floor, wall and box obstacle as cubes; the cylinder obstacle; all extruded to the planar height.
  EXPECT_EQ((*arena_e)["cubes"].size(), 3u);
  ASSERT_EQ((*arena_e)["cylinders"].size(), 1u);
  EXPECT_DOUBLE_EQ((*arena_e)["cylinders"][0]["size"]["z"].get<double>(), kPlanarObstacleHeightM);
  const json* r0 = find_entity(s, "robot_0");
  EXPECT_EQ((*r0)["metadata"][0]["value"], "potential field");
  const auto orange = mode_colour(2);
  EXPECT_DOUBLE_EQ((*r0)["cylinders"][0]["color"]["r"].get<double>(), orange.r);
}

TEST(FoxgloveScene, UnderwaterSeabedRocksSurfaceAndAuvsAtDepth) {
  Collected c;
  c.dut.feed("levyswarm_msgs/msg/Arena", 0, encode(arena(10)));
  c.dut.feed("levyswarm_msgs/msg/BeaconStates", 0, encode(beacons()));
  c.dut.feed("levyswarm_msgs/msg/GroundTruth", 0, encode(truth(0, 0.3, -3.5)));
  const auto s = c.scenes().at(0);
  const json* a = find_entity(s, "arena");
  ASSERT_NE(a, nullptr);
  const auto& cubes = (*a)["cubes"];
  ASSERT_EQ(cubes.size(), 4u);  // seabed, wall, box rock, surface
  EXPECT_NEAR(cubes[0]["pose"]["position"]["z"].get<double>(), -10.05, 1e-12);       // seabed
  EXPECT_NEAR(cubes[2]["pose"]["position"]["z"].get<double>(), -10 + 1.5 / 2, 1e-12);  // the rock on it
  EXPECT_DOUBLE_EQ(cubes[2]["size"]["z"].get<double>(), 1.5);
  EXPECT_NEAR(cubes[3]["pose"]["position"]["z"].get<double>(), -0.005, 1e-12);      // surface
  EXPECT_LT(cubes[3]["color"]["a"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ((*a)["cylinders"][0]["size"]["z"].get<double>(), 2.0);
  // An AUV: its hull along its frame's x, the frame at its depth and heading.
  const json* r0 = find_entity(s, "robot_0");
  EXPECT_EQ((*r0)["frame_id"], "robot_0");
  const auto& hull = (*r0)["cylinders"][0]["pose"]["orientation"];
  EXPECT_NEAR(hull["y"].get<double>(), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(hull["w"].get<double>(), std::sqrt(0.5), 1e-6);
  const auto tf = json::parse(c.out.at(0).json);
  EXPECT_EQ(tf["child_frame_id"], "robot_0");
  EXPECT_DOUBLE_EQ(tf["translation"]["z"].get<double>(), -3.5);
  EXPECT_NEAR(yaw_of(tf["rotation"]), 0.3, 1e-5);
  // The pheromone of a found target is a sphere underwater (a 3D radius).
  const json* found = find_entity(s, "target_0");
  ASSERT_EQ((*found)["spheres"].size(), 2u);
  EXPECT_DOUBLE_EQ((*found)["spheres"][1]["size"]["z"].get<double>(), 4.0);
}

TEST(FoxgloveScene, SchemasAreJsonWithTheirNames) {
  const auto s = json::parse(scene_update_schema());
  EXPECT_EQ(s["title"], "foxglove.SceneUpdate");
  EXPECT_TRUE(s["properties"].contains("entities"));
  const auto t = json::parse(frame_transform_schema());
  EXPECT_EQ(t["title"], "foxglove.FrameTransform");
  EXPECT_TRUE(t["properties"].contains("child_frame_id"));
}

}  // namespace
}  // namespace levyswarm::view::foxglove
