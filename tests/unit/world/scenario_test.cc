#include "levyswarm/world/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "levyswarm/world/sensors.h"

namespace levyswarm::world {
namespace {

// Independent geometry: signed distance to an obstacle, written apart from world/src.
double distance_to(const Obstacle& o, double x, double y) {
  // Cheap lower bound first: the distance to the bounding circle.
  const double bound =
      o.kind == ShapeKind::kCylinder ? o.radius_m : std::hypot(o.half_x_m, o.half_y_m);
  const double lower = std::hypot(x - o.x_m, y - o.y_m) - bound;
  if (lower > 0.5) return lower;
  if (o.kind == ShapeKind::kCylinder) return std::hypot(x - o.x_m, y - o.y_m) - o.radius_m;
  const double c = std::cos(o.yaw_rad);
  const double s = std::sin(o.yaw_rad);
  const double lx = c * (x - o.x_m) + s * (y - o.y_m);
  const double ly = -s * (x - o.x_m) + c * (y - o.y_m);
  const double qx = std::abs(lx) - o.half_x_m;
  const double qy = std::abs(ly) - o.half_y_m;
  if (qx <= 0 && qy <= 0) return std::max(qx, qy);
  return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
}

double distance_to_statics(const Scenario& sc, double x, double y) {
  double d = 1e300;
  for (const auto& o : sc.walls) d = std::min(d, distance_to(o, x, y));
  for (const auto& o : sc.obstacles) d = std::min(d, distance_to(o, x, y));
  return d;
}

// Labels the 4-connected components of the cells whose centre is farther than `inflation`
// from every wall and obstacle.
struct Components {
  double cell;
  int nx, ny;
  std::vector<int> label;  // -1 blocked
  std::vector<int> size;

  int at(double x, double y) const {
    const int i = static_cast<int>(x / cell);
    const int j = static_cast<int>(y / cell);
    if (i < 0 || j < 0 || i >= nx || j >= ny) return -1;
    return label[j * nx + i];
  }
};

Components flood_fill(const Scenario& sc, double inflation, double cell) {
  Components c{cell, static_cast<int>(sc.config.arena.width_m / cell),
               static_cast<int>(sc.config.arena.height_m / cell), {}, {}};
  c.label.assign(c.nx * c.ny, -2);
  for (int j = 0; j < c.ny; ++j) {
    for (int i = 0; i < c.nx; ++i) {
      if (distance_to_statics(sc, (i + 0.5) * cell, (j + 0.5) * cell) <= inflation) {
        c.label[j * c.nx + i] = -1;
      }
    }
  }
  for (int start = 0; start < c.nx * c.ny; ++start) {
    if (c.label[start] != -2) continue;
    const int id = static_cast<int>(c.size.size());
    c.size.push_back(0);
    std::queue<int> open;
    open.push(start);
    c.label[start] = id;
    while (!open.empty()) {
      const int k = open.front();
      open.pop();
      ++c.size[id];
      const int i = k % c.nx;
      const int j = k / c.nx;
      const int next[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& n : next) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= c.nx || n[1] >= c.ny) continue;
        const int m = n[1] * c.nx + n[0];
        if (c.label[m] == -2) {
          c.label[m] = id;
          open.push(m);
        }
      }
    }
  }
  return c;
}

ScenarioConfig dense_config() {
  ScenarioConfig c;
  c.obstacles.count = 130;
  c.robot_count = 40;
  c.target_count = 12;
  return c;
}

void expect_connected_and_reachable(const Scenario& sc) {
  const double r = sc.config.robot.radius_m;
  const Components comp = flood_fill(sc, r, 0.04);
  ASSERT_FALSE(comp.size.empty());
  const int main = static_cast<int>(std::max_element(comp.size.begin(), comp.size.end()) -
                                    comp.size.begin());
  int total = 0;
  for (int s : comp.size) total += s;
  // Pockets smaller than the generator's grid cell may exist; nothing larger.
  EXPECT_GE(comp.size[main], 0.995 * total) << "seed " << sc.seed;
  for (const auto& p : sc.robot_starts) {
    EXPECT_EQ(comp.at(p.x_m, p.y_m), main) << "robot at " << p.x_m << ", " << p.y_m;
  }
  for (const auto& t : sc.targets) {
    EXPECT_EQ(comp.at(t.x_m, t.y_m), main) << "target at " << t.x_m << ", " << t.y_m;
  }
}

TEST(BuildScenario, FreeSpaceStaysConnectedOverManySeeds) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    expect_connected_and_reachable(build_scenario(ScenarioConfig{}, seed));
  }
  // Dense enough that unchecked placement disconnects most arenas.
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    expect_connected_and_reachable(build_scenario(dense_config(), seed));
  }
}

TEST(BuildScenario, NothingSpawnsOverlapping) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    ScenarioConfig c = dense_config();
    c.robot_count = 300;
    const Scenario sc = build_scenario(c, seed);
    const double r = c.robot.radius_m;
    ASSERT_EQ(sc.robot_starts.size(), 300u);
    for (size_t i = 0; i < sc.robot_starts.size(); ++i) {
      const Pose2& a = sc.robot_starts[i];
      EXPECT_GE(distance_to_statics(sc, a.x_m, a.y_m), r);
      for (size_t j = i + 1; j < sc.robot_starts.size(); ++j) {
        const Pose2& b = sc.robot_starts[j];
        EXPECT_GE(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), 2 * r);
      }
    }
    for (const auto& t : sc.targets) EXPECT_GT(distance_to_statics(sc, t.x_m, t.y_m), 0.0);
  }
}

TEST(BuildScenario, ObstaclesHaveSeveralShapesAndSizesInsideTheArena) {
  ScenarioConfig c;
  const Scenario sc = build_scenario(c, 5);
  ASSERT_EQ(sc.obstacles.size(), 20u);
  int boxes = 0;
  int cylinders = 0;
  double smallest = 1e9;
  double largest = 0;
  for (const auto& o : sc.obstacles) {
    const double size =
        o.kind == ShapeKind::kCylinder ? 2 * o.radius_m : 2 * std::max(o.half_x_m, o.half_y_m);
    (o.kind == ShapeKind::kCylinder ? cylinders : boxes)++;
    smallest = std::min(smallest, size);
    largest = std::max(largest, size);
    EXPECT_GE(size, c.obstacles.min_size_m - 1e-12);
    EXPECT_LE(size, c.obstacles.max_size_m + 1e-12);
    EXPECT_GT(o.x_m, 0.0);
    EXPECT_LT(o.x_m, c.arena.width_m);
    EXPECT_GT(o.y_m, 0.0);
    EXPECT_LT(o.y_m, c.arena.height_m);
  }
  EXPECT_GT(boxes, 0);
  EXPECT_GT(cylinders, 0);
  EXPECT_LT(smallest, largest / 1.5);
  ASSERT_EQ(sc.walls.size(), 4u);
}

bool same(const Scenario& a, const Scenario& b) {
  if (a.obstacles.size() != b.obstacles.size() || a.targets.size() != b.targets.size() ||
      a.robot_starts.size() != b.robot_starts.size()) {
    return false;
  }
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    const auto& p = a.obstacles[i];
    const auto& q = b.obstacles[i];
    if (p.kind != q.kind || p.x_m != q.x_m || p.y_m != q.y_m || p.yaw_rad != q.yaw_rad ||
        p.half_x_m != q.half_x_m || p.half_y_m != q.half_y_m || p.radius_m != q.radius_m) {
      return false;
    }
  }
  for (size_t i = 0; i < a.targets.size(); ++i) {
    if (a.targets[i].x_m != b.targets[i].x_m || a.targets[i].y_m != b.targets[i].y_m) return false;
  }
  for (size_t i = 0; i < a.robot_starts.size(); ++i) {
    const auto& p = a.robot_starts[i];
    const auto& q = b.robot_starts[i];
    if (p.x_m != q.x_m || p.y_m != q.y_m || p.yaw_rad != q.yaw_rad) return false;
  }
  return true;
}

TEST(BuildScenario, IsAPureFunctionOfConfigAndSeed) {
  EXPECT_TRUE(same(build_scenario(ScenarioConfig{}, 99), build_scenario(ScenarioConfig{}, 99)));
  EXPECT_FALSE(same(build_scenario(ScenarioConfig{}, 99), build_scenario(ScenarioConfig{}, 100)));
}

TEST(BuildScenario, MoreRobotsKeepTheSameObstaclesAndTargets) {
  ScenarioConfig few;
  ScenarioConfig many;
  many.robot_count = 50;
  const Scenario a = build_scenario(few, 8);
  const Scenario b = build_scenario(many, 8);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (size_t i = 0; i < a.obstacles.size(); ++i) EXPECT_EQ(a.obstacles[i].x_m, b.obstacles[i].x_m);
  for (size_t i = 0; i < a.targets.size(); ++i) EXPECT_EQ(a.targets[i].x_m, b.targets[i].x_m);
}

TEST(BuildScenario, TargetPatchesGatherTheDrawnTargets) {
  ScenarioConfig c;
  c.arena.width_m = 30;
  c.arena.height_m = 30;
  c.target_count = 8;
  const Scenario uniform = build_scenario(c, 4);
  c.target_patches = {.count = 2, .radius_m = 3.0};
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Scenario sc = build_scenario(c, seed);
    ASSERT_EQ(sc.targets.size(), 8u);
    // Target j lies in patch j mod 2: any two of one patch are within its diameter.
    for (size_t i = 0; i < 8; ++i)
      for (size_t j = i + 2; j < 8; j += 2)
        EXPECT_LE(std::hypot(sc.targets[i].x_m - sc.targets[j].x_m, sc.targets[i].y_m - sc.targets[j].y_m),
                  6.0 + 1e-12) << "seed " << seed;
  }
  // The check can fail: uniform targets in a 30 m arena are not that close.
  double widest = 0.0;
  for (size_t i = 0; i < 8; ++i)
    for (size_t j = i + 2; j < 8; j += 2)
      widest = std::max(widest, std::hypot(uniform.targets[i].x_m - uniform.targets[j].x_m,
                                           uniform.targets[i].y_m - uniform.targets[j].y_m));
  EXPECT_GT(widest, 6.0);
  // Back to no patches, the same targets as the config that never had any (that these are the
  // draws of before patches existed is what the golden hashes of the README's runs check).
  c.target_patches = {};
  EXPECT_EQ(build_scenario(c, 4).targets[5].x_m, uniform.targets[5].x_m);
  c.target_patches = {.count = 1, .radius_m = 0.0};
  EXPECT_THROW(build_scenario(c, 1), std::invalid_argument);
}

TEST(BuildScenario, UsesExplicitListsFirst) {
  ScenarioConfig c;
  c.obstacles.count = 0;
  Obstacle o;
  o.kind = ShapeKind::kCylinder;
  o.x_m = 10;
  o.y_m = 10;
  o.radius_m = 1;
  c.explicit_obstacles = {o};
  c.explicit_targets = {{3, 4, 0}};
  c.explicit_robots = {{2, 2, 0.5}};
  c.robot_count = 3;
  c.target_count = 2;
  const Scenario sc = build_scenario(c, 1);
  ASSERT_EQ(sc.obstacles.size(), 1u);
  EXPECT_EQ(sc.targets[0].x_m, 3);
  EXPECT_EQ(sc.robot_starts[0].yaw_rad, 0.5);
  EXPECT_EQ(sc.robot_starts.size(), 3u);
  EXPECT_EQ(sc.targets.size(), 2u);
}

TEST(BuildScenario, RejectsExplicitRobotsThatOverlap) {
  ScenarioConfig c;
  c.obstacles.count = 0;
  c.robot_count = 2;
  c.explicit_robots = {{5, 5, 0}, {5.2, 5, 0}};
  EXPECT_THROW(build_scenario(c, 1), std::invalid_argument);
}

TEST(BuildScenario, SaysSoWhenTheArenaIsTooCrowded) {
  ScenarioConfig c;
  c.robot_count = 3000;  // 0.15 m discs cover more than random placement can pack here
  try {
    build_scenario(c, 1);
    FAIL() << "expected a placement failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("too crowded"), std::string::npos) << e.what();
  }
}

double nearest_target(const Scenario& sc, const Pose2& p) {
  double d = 1e300;
  for (const auto& t : sc.targets) d = std::min(d, std::hypot(t.x_m - p.x_m, t.y_m - p.y_m));
  return d;
}

TEST(BuildScenario, RobotsStartOutOfEveryTargetsSensingRange) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    ScenarioConfig c;
    c.robot_count = 300;
    const Scenario sc = build_scenario(c, seed);
    ASSERT_EQ(sc.robot_starts.size(), 300u);
    for (const auto& p : sc.robot_starts) {
      EXPECT_GT(nearest_target(sc, p), c.targets.sensing_range_m) << "seed " << seed;
    }
    // So no robot hears an unfound target at time 0.
    std::vector<SensorFrame> readings;
    sense_all(sc, init_state(sc), make_beacons(sc), readings);
    for (std::size_t i = 0; i < readings.size(); ++i) EXPECT_TRUE(readings[i].beacons.empty()) << "robot " << i;
  }
}

TEST(BuildScenario, RobotsMayStartNearTargetsWhenAllowed) {
  ScenarioConfig c;
  c.robot_count = 300;
  c.robots_clear_of_targets = false;
  const Scenario sc = build_scenario(c, 1);
  int near = 0;
  for (const auto& p : sc.robot_starts) near += nearest_target(sc, p) <= c.targets.sensing_range_m;
  EXPECT_GT(near, 0);  // ~7 % of the free space is within 1 m of one of 8 targets
}

TEST(BuildScenario, SaysSoWhenTargetsLeaveNoRoomForRobots) {
  ScenarioConfig c;
  c.target_count = 300;  // discs of 3 m around 300 targets cover the whole arena
  c.targets.sensing_range_m = 3.0;
  try {
    build_scenario(c, 1);
    FAIL() << "expected a placement failure";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("too crowded"), std::string::npos) << what;
    EXPECT_NE(what.find("targets.sensing_range_m"), std::string::npos) << what;
    EXPECT_NE(what.find("robots_clear_of_targets"), std::string::npos) << what;
  }
  c.robots_clear_of_targets = false;
  EXPECT_NO_THROW(build_scenario(c, 1));
}

void expect_invalid(ScenarioConfig c, const std::string& field) {
  try {
    c.validate();
    FAIL() << "expected " << field << " to be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ScenarioConfig, DefaultsAreValid) { EXPECT_NO_THROW(ScenarioConfig{}.validate()); }

TEST(ScenarioConfig, RejectsOutOfRangeFieldsByName) {
  ScenarioConfig c;
  c.robot.radius_m = -1;
  expect_invalid(c, "robot.radius_m");
  c = {};
  c.obstacles.clearance_m = 0.1;
  expect_invalid(c, "obstacles.clearance_m");
  c = {};
  c.obstacles.cylinder_fraction = 1.5;
  expect_invalid(c, "obstacles.cylinder_fraction");
  c = {};
  c.ir.rays_per_sensor = 0;
  expect_invalid(c, "ir.rays_per_sensor");
  c = {};
  c.dt_s = 0;
  expect_invalid(c, "dt_s");
  c = {};
  c.robot.max_speed_mps = 10;  // 0.32 m per step > radius
  expect_invalid(c, "robot.max_speed_mps");
  c = {};
  c.explicit_targets = std::vector<Point3>(9);
  expect_invalid(c, "explicit_targets");
  c = {};
  c.robot_count = 0;
  expect_invalid(c, "robot_count");
}

}  // namespace
}  // namespace levyswarm::world
