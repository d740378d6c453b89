// Line of sight of the neighbour and target sensors, and the fading pheromone (issue 15,
// part 4): against a brute-force check over every static shape, crafted scenes, the 3D rocks,
// and golden traces that prove line_of_sight: false reads what the code before it read.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "crafted_scenario.h"
#include "geometry.h"
#include "levyswarm/agents/rng.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"

namespace levyswarm::world {
namespace {

// --- Brute force, written apart from the sensors' tree query and box filters ---------------

// The segment a-b meets a shape: ray_cast against every wall and obstacle, in a plain loop.
bool blocked_by_ray_casts(const Scenario& sc, double ax, double ay, double bx, double by) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double length = std::sqrt(dx * dx + dy * dy);
  for (const auto* list : {&sc.walls, &sc.obstacles}) {
    for (const Obstacle& o : *list) {
      const internal::StaticShape s = internal::make_static_shape(o);
      if (internal::ray_cast(s, ax, ay, dx / length, dy / length) <= length) return true;
    }
  }
  return false;
}

// (x, y, z) inside an obstacle grown by `grow` metres (negative: shrunk); z is checked only
// against [bottom, top] of a rock (pass an infinite slab in 2D).
bool inside(const Obstacle& o, double x, double y, double z, double bottom, double top,
            double grow) {
  if (z < bottom - grow || z > top + grow) return false;
  const double dx = x - o.x_m;
  const double dy = y - o.y_m;
  if (o.kind == ShapeKind::kCylinder) return std::hypot(dx, dy) <= o.radius_m + grow;
  const double lx = std::cos(o.yaw_rad) * dx + std::sin(o.yaw_rad) * dy;
  const double ly = -std::sin(o.yaw_rad) * dx + std::cos(o.yaw_rad) * dy;
  return std::abs(lx) <= o.half_x_m + grow && std::abs(ly) <= o.half_y_m + grow;
}

// Dense sampling of a segment, sound either way: kBlocked if a sample lies inside a shape
// shrunk by 1 mm, kFree if no sample (1.5 mm apart) lies inside any shape grown by 1 mm, else
// kGrazing (the segment passes within a millimetre of a surface).
enum class Sampled { kBlocked, kFree, kGrazing };
constexpr double kMargin_m = 1e-3;

struct Rock {
  Obstacle footprint;
  double bottom = -kHuge, top = kHuge;
  static constexpr double kHuge = 1e9;
};

Sampled sample_segment(const std::vector<Rock>& shapes, const std::array<double, 3>& a,
                       const std::array<double, 3>& b) {
  const double length = std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
  const int n = static_cast<int>(length / (1.5 * kMargin_m)) + 2;
  bool near = false;
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    const double x = a[0] + t * (b[0] - a[0]);
    const double y = a[1] + t * (b[1] - a[1]);
    const double z = a[2] + t * (b[2] - a[2]);
    for (const Rock& r : shapes) {
      if (inside(r.footprint, x, y, z, r.bottom, r.top, -kMargin_m)) return Sampled::kBlocked;
      near |= inside(r.footprint, x, y, z, r.bottom, r.top, kMargin_m);
    }
  }
  return near ? Sampled::kGrazing : Sampled::kFree;
}

std::vector<Rock> planar_shapes(const Scenario& sc) {
  std::vector<Rock> out;
  for (const auto* list : {&sc.walls, &sc.obstacles})
    for (const Obstacle& o : *list) out.push_back({o});
  return out;
}

std::vector<Rock> rocks(const Scenario& sc) {
  std::vector<Rock> out;
  const double depth = sc.config.underwater.depth_m;
  for (const Obstacle& o : sc.obstacles)
    out.push_back({o, -depth, -depth + std::min(o.height_m, depth)});
  return out;
}

std::set<int> neighbour_ids(const SensorFrame& r) {
  std::set<int> ids;
  for (const auto& nb : r.neighbours) ids.insert(nb.id);
  return ids;
}

std::set<int> beacon_ids(const SensorFrame& r, bool repelling) {
  std::set<int> ids;
  for (const auto& b : r.beacons)
    if (b.repelling == repelling) ids.insert(b.target_id);
  return ids;
}

ScenarioConfig random_planar(bool sight) {
  ScenarioConfig c;
  c.robot_count = 120;
  c.target_count = 16;
  c.obstacles.count = 30;
  c.robots_clear_of_targets = false;
  c.neighbours.range_m = 3.0;  // wide ranges: many pairs cross an obstacle
  c.targets.sensing_range_m = 2.5;
  c.neighbours.line_of_sight = sight;
  c.targets.line_of_sight = sight;
  return c;
}

TEST(LineOfSight, NeighboursAndTargetsAgreeWithABruteForceOverEveryShape) {
  for (uint64_t seed : {1, 2, 3, 4}) {
    const Scenario sc = build_scenario(random_planar(true), seed);
    const Scenario blind = build_scenario(random_planar(false), seed);
    const WorldState state = init_state(sc);
    const BeaconSet beacons = make_beacons(sc);
    std::vector<SensorFrame> seen, all;
    sense_all(sc, state, beacons, seen, 2);
    sense_all(blind, state, beacons, all);
    const std::vector<Rock> shapes = planar_shapes(sc);
    int hidden = 0, visible = 0, grazing = 0;
    const auto& bodies = state.bodies;
    for (size_t i = 0; i < bodies.size(); ++i) {
      std::set<int> expected, in_range;
      for (size_t j = 0; j < bodies.size(); ++j) {
        if (j == i) continue;
        const double dx = bodies[j].x_m - bodies[i].x_m;
        const double dy = bodies[j].y_m - bodies[i].y_m;
        if (dx * dx + dy * dy > sc.config.neighbours.range_m * sc.config.neighbours.range_m)
          continue;
        in_range.insert(static_cast<int>(j));
        const bool blocked =
            blocked_by_ray_casts(sc, bodies[i].x_m, bodies[i].y_m, bodies[j].x_m, bodies[j].y_m);
        if (!blocked) expected.insert(static_cast<int>(j));
        hidden += blocked;
        visible += !blocked;
        const Sampled s = sample_segment(shapes, {bodies[i].x_m, bodies[i].y_m, 0.0},
                                         {bodies[j].x_m, bodies[j].y_m, 0.0});
        if (s == Sampled::kGrazing) ++grazing;
        else EXPECT_EQ(blocked, s == Sampled::kBlocked) << "seed " << seed << " " << i << "-" << j;
      }
      EXPECT_EQ(neighbour_ids(seen[i]), expected) << "seed " << seed << " robot " << i;
      // IR rays are not affected: the same bits either way.
      EXPECT_EQ(seen[i].ir_ranges_m, all[i].ir_ranges_m) << "seed " << seed << " robot " << i;
      EXPECT_EQ(neighbour_ids(all[i]), in_range) << "seed " << seed << " robot " << i;

      std::set<int> targets, targets_in_range;
      for (const Target& t : beacons.targets()) {
        const double dx = t.x_m - bodies[i].x_m;
        const double dy = t.y_m - bodies[i].y_m;
        const double r = sc.config.targets.sensing_range_m;
        if (dx * dx + dy * dy > r * r) continue;
        targets_in_range.insert(t.id);
        if (!blocked_by_ray_casts(sc, bodies[i].x_m, bodies[i].y_m, t.x_m, t.y_m))
          targets.insert(t.id);
      }
      EXPECT_EQ(beacon_ids(seen[i], false), targets) << "seed " << seed << " robot " << i;
      EXPECT_EQ(beacon_ids(all[i], false), targets_in_range) << "seed " << seed << " robot " << i;
    }
    // The scenes test something: many hidden pairs, many seen, hardly any grazing.
    EXPECT_GT(hidden, 40) << "seed " << seed;
    EXPECT_GT(visible, 500) << "seed " << seed;
    EXPECT_LT(grazing, 5) << "seed " << seed;
  }
}

TEST(LineOfSight, AFoundTargetsPheromoneIsHeardThroughObstacles) {
  for (uint64_t seed : {1, 2}) {
    const Scenario sc = build_scenario(random_planar(true), seed);
    const WorldState state = init_state(sc);
    BeaconSet beacons = make_beacons(sc);
    const BeaconSet unfound = make_beacons(sc);
    for (const Target& t : unfound.targets())
      ASSERT_EQ(beacons.claim(0, t.id, t.x_m, t.y_m, t.z_m, 1, 0.032, 1.0), ClaimResult::kAccepted);
    std::vector<SensorFrame> out;
    sense_all(sc, state, beacons, out);
    int through = 0;
    for (size_t i = 0; i < state.bodies.size(); ++i) {
      const BodyState& b = state.bodies[i];
      std::set<int> expected;
      for (const Target& t : beacons.targets()) {
        const double d = std::hypot(t.x_m - b.x_m, t.y_m - b.y_m);
        if (d > sc.config.targets.pheromone_radius_m) continue;
        expected.insert(t.id);
        through += blocked_by_ray_casts(sc, b.x_m, b.y_m, t.x_m, t.y_m);
      }
      EXPECT_EQ(beacon_ids(out[i], true), expected) << "robot " << i;
      EXPECT_TRUE(beacon_ids(out[i], false).empty());
    }
    EXPECT_GT(through, 10) << "seed " << seed;
  }
}

// --- Crafted scenes ---------------------------------------------------------------------------

using levyswarm::testing::crafted;

Obstacle box(double x, double y, double hx, double hy) {
  Obstacle o;
  o.kind = ShapeKind::kBox;
  o.x_m = x;
  o.y_m = y;
  o.half_x_m = hx;
  o.half_y_m = hy;
  return o;
}

Obstacle pole(double x, double y, double r) {
  Obstacle o;
  o.kind = ShapeKind::kCylinder;
  o.x_m = x;
  o.y_m = y;
  o.radius_m = r;
  return o;
}

std::vector<SensorFrame> read_all(const ScenarioConfig& c, const BeaconSet* beacons = nullptr,
                                     double time_s = 0.0) {
  const Scenario sc = build_scenario(c, 1);
  WorldState state = init_state(sc);
  state.time_s = time_s;
  std::vector<SensorFrame> out;
  sense_all(sc, state, beacons ? *beacons : make_beacons(sc), out);
  return out;
}

TEST(LineOfSight, AWallBetweenTwoRobotsHidesThemFromEachOther) {
  // A thin wall at x = 5.5 from y = 9 to 11; robot 2 stands clear of it.
  ScenarioConfig c = crafted({{5, 10, 0}, {6, 10, 0}, {5, 11.3, 0}}, {box(5.5, 10, 0.05, 1.0)});
  auto r = read_all(c);
  EXPECT_EQ(neighbour_ids(r[0]), (std::set<int>{2}));
  EXPECT_EQ(neighbour_ids(r[1]), (std::set<int>{}));  // 2 is 1.61 m away, beyond 1.5
  EXPECT_EQ(neighbour_ids(r[2]), (std::set<int>{0}));
  c.neighbours.line_of_sight = false;
  r = read_all(c);
  EXPECT_EQ(neighbour_ids(r[0]), (std::set<int>{1, 2}));
  EXPECT_EQ(neighbour_ids(r[1]), (std::set<int>{0}));
}

TEST(LineOfSight, OtherRobotsDoNotBlock) {
  const ScenarioConfig c = crafted({{5, 10, 0}, {5.5, 10, 0}, {6, 10, 0}}, {});
  const auto r = read_all(c);
  EXPECT_EQ(neighbour_ids(r[0]), (std::set<int>{1, 2}));
}

TEST(LineOfSight, AnObstacleHidesATargetButNotItsPheromone) {
  // Robot 0 faces a pole with the target behind it; robot 1 sees the target in the open.
  ScenarioConfig c =
      crafted({{5, 10, 0}, {5.9, 10.8, 0}}, {pole(5.45, 10, 0.2)}, {{5.9, 10, 0}});
  auto r = read_all(c);
  EXPECT_TRUE(r[0].beacons.empty());
  EXPECT_EQ(beacon_ids(r[1], false), (std::set<int>{0}));
  // Once found, robot 0 hears its pheromone through the pole.
  const Scenario sc = build_scenario(c, 1);
  BeaconSet beacons = make_beacons(sc);
  ASSERT_EQ(beacons.claim(1, 0, 5.9, 10.8, 0.0, 1, 0.032, 1.0), ClaimResult::kAccepted);
  r = read_all(c, &beacons);
  EXPECT_EQ(beacon_ids(r[0], true), (std::set<int>{0}));
  // Without line of sight the unfound target is seen through the pole.
  c.targets.line_of_sight = false;
  r = read_all(c);
  EXPECT_EQ(beacon_ids(r[0], false), (std::set<int>{0}));
  // Each sensor's switch is its own: neighbours stay hidden by a wall.
  ScenarioConfig w = crafted({{5, 10, 0}, {6, 10, 0}}, {box(5.5, 10, 0.05, 1.0)});
  w.targets.line_of_sight = false;
  EXPECT_TRUE(read_all(w)[0].neighbours.empty());
}

// --- The fading pheromone ---------------------------------------------------------------------

TEST(Pheromone, RadiusHalvesEveryHalfLifeAfterTheTargetIsFound) {
  // A target 2 m from robot 0, found at t = 1 s; radius 3 m, half-life 10 s: heard while
  // 3 x 2^(-(t - 1) / 10) >= 2, i.e. until t = 1 + 10 log2(1.5) = 6.85 s.
  ScenarioConfig c = crafted({{5, 10, 0}, {7, 11, 0}}, {}, {{7, 10, 0}});
  c.targets.pheromone_half_life_s = 10.0;
  const Scenario sc = build_scenario(c, 1);
  BeaconSet beacons = make_beacons(sc);
  ASSERT_EQ(beacons.claim(1, 0, 7, 11, 0.0, 31, 1.0, 1.0), ClaimResult::kAccepted);
  auto heard = [&](double t) { return beacon_ids(read_all(c, &beacons, t)[0], true).size(); };
  EXPECT_EQ(heard(0.5), 1u);  // before the claim's time: the full radius
  EXPECT_EQ(heard(6.8), 1u);
  EXPECT_EQ(heard(6.9), 0u);
  EXPECT_EQ(heard(100.0), 0u);
  c.targets.pheromone_half_life_s = 0.0;  // never fades
  EXPECT_EQ(heard(1e6), 1u);
}

TEST(Pheromone, RadiusFormula) {
  EXPECT_EQ(internal::pheromone_radius(3.0, 1.0, 11.0, 10.0), 1.5);
  EXPECT_EQ(internal::pheromone_radius(3.0, 1.0, 21.0, 10.0), 0.75);
  EXPECT_EQ(internal::pheromone_radius(3.0, 1.0, 0.0, 10.0), 3.0);
  EXPECT_EQ(internal::pheromone_radius(3.0, 1.0, 1e9, 0.0), 3.0);
  ScenarioConfig c;
  c.targets.pheromone_half_life_s = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

// --- Revisitable targets ----------------------------------------------------------------------

TEST(Regrowth, ARegrownTargetIsSensedAsUnfoundAndItsPheromoneStops) {
  // Robot 0 2 m from the target, robot 1 on it; regrowth 1 s = 31.25 steps of 32 ms: 31.
  ScenarioConfig c = crafted({{5, 10, 0}, {7, 10.5, 0}}, {}, {{7, 10, 0}});
  c.targets.regrow_s = 1.0;
  EXPECT_EQ(regrow_steps(c), 31u);
  const Scenario sc = build_scenario(c, 1);
  BeaconSet beacons = make_beacons(sc);
  EXPECT_EQ(beacons.regrow_steps(), 31u);
  ASSERT_EQ(beacons.claim(1, 0, 7, 10.5, 0.0, 0, 0.0, 1.0), ClaimResult::kAccepted);
  EXPECT_EQ(beacon_ids(read_all(c, &beacons, 0.5)[0], true).size(), 1u);  // its pheromone
  beacons.rearm(31);
  const auto frames = read_all(c, &beacons, 0.992);
  EXPECT_EQ(beacon_ids(frames[0], true).size(), 0u);   // no pheromone
  EXPECT_EQ(beacon_ids(frames[1], false).size(), 1u);  // robot 1 detects it again
}

TEST(Regrowth, ARegrowthShorterThanAStepIsRefused) {
  ScenarioConfig c;
  c.targets.regrow_s = 0.01;  // dt 32 ms
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.targets.regrow_s = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.targets.regrow_s = 0.0;
  EXPECT_EQ(regrow_steps(c), 0u);
  EXPECT_NO_THROW(c.validate());
}

// --- Underwater -------------------------------------------------------------------------------

ScenarioConfig wet(std::vector<Pose2> robots, std::vector<Obstacle> rocks,
                   std::vector<Point3> targets = {}) {
  ScenarioConfig c = crafted(std::move(robots), std::move(rocks), std::move(targets));
  c.underwater.enabled = true;
  c.ir.max_range_m = 2.0;
  c.targets.sensing_range_m = 1.5;
  c.underwater.ranging.dropout_probability = 0.0;
  c.underwater.target_detection_probability = 1.0;
  return c;
}

TEST(LineOfSight3D, ARockHidesAuvsBelowItsTopButNotAbove) {
  Obstacle rock = box(5.5, 10, 0.2, 1.0);
  rock.height_m = 3.0;  // seabed at -10: top at -7
  auto sees = [](const ScenarioConfig& c) {
    std::vector<SensorFrame> r;
    const Scenario sc = build_scenario(c, 1);
    sense_all(sc, init_state(sc), make_beacons(sc), r);
    return !r[0].neighbours.empty();
  };
  EXPECT_FALSE(sees(wet({{4.5, 10, 0, -8}, {6.5, 10, 0, -8}}, {rock})));
  EXPECT_TRUE(sees(wet({{4.5, 10, 0, -6}, {6.5, 10, 0, -6}}, {rock})));
  // From -8 to -6: over the rock (x in [5.3, 5.7]) the segment is at z in [-7.2, -6.8], so it
  // cuts the rock's top edge.
  EXPECT_FALSE(sees(wet({{4.5, 10, 0, -8}, {6.5, 10, 0, -6}}, {rock})));
  // From -8 to -5: over the rock z is in [-6.8, -6.2], above the top: in sight (3.6 m < 4 m).
  EXPECT_TRUE(sees(wet({{4.5, 10, 0, -8}, {6.5, 10, 0, -5}}, {rock})));
  ScenarioConfig off = wet({{4.5, 10, 0, -8}, {6.5, 10, 0, -8}}, {rock});
  off.underwater.ranging.line_of_sight = false;
  EXPECT_TRUE(sees(off));
}

TEST(LineOfSight3D, ARockHidesATargetButNotItsPheromone) {
  Obstacle rock = pole(5.5, 10, 0.2);
  rock.height_m = 2.0;
  // The target 1.48 m away (within 1.5 m), behind a rock 2 m high.
  ScenarioConfig c = wet({{4.9, 10, 0, -9}}, {rock}, {{6.2, 10, -9.7}});
  const Scenario sc = build_scenario(c, 1);
  const WorldState state = init_state(sc);
  BeaconSet beacons = make_beacons(sc);
  SensorFrame r;
  sense(sc, state, beacons, 0, r);
  EXPECT_TRUE(r.beacons.empty());
  c.targets.line_of_sight = false;
  const Scenario open = build_scenario(c, 1);
  sense(open, state, beacons, 0, r);
  EXPECT_EQ(beacon_ids(r, false), (std::set<int>{0}));
  ASSERT_EQ(beacons.claim(0, 0, 6.2, 10, -9.7, 1, 0.032, 1.5), ClaimResult::kAccepted);
  sense(sc, state, beacons, 0, r);
  EXPECT_EQ(beacon_ids(r, true), (std::set<int>{0}));
}

TEST(LineOfSight3D, RangingAgreesWithADenseSamplingOfEverySegment) {
  for (uint64_t seed : {1, 2, 3}) {
    ScenarioConfig c;
    c.underwater.enabled = true;
    c.robot_count = 40;
    c.target_count = 0;
    c.obstacles.count = 30;
    c.ir.max_range_m = 2.0;
    c.underwater.ranging.dropout_probability = 0.0;
    c.underwater.ranging.range_m = 6.0;
    c.underwater.min_start_depth_m = 6.0;  // low enough for rocks of 1-3.5 m to matter
    c.underwater.max_start_depth_m = 9.0;
    c.underwater.min_rock_height_m = 1.0;
    c.underwater.max_rock_height_m = 3.5;
    const Scenario sc = build_scenario(c, seed);
    const WorldState state = init_state(sc);
    std::vector<SensorFrame> out;
    sense_all(sc, state, make_beacons(sc), out);
    const std::vector<Rock> shapes = rocks(sc);
    int hidden = 0, visible = 0, grazing = 0;
    const auto& b = state.bodies;
    for (size_t i = 0; i < b.size(); ++i) {
      const std::set<int> got = neighbour_ids(out[i]);
      for (size_t j = 0; j < b.size(); ++j) {
        if (j == i) continue;
        const double d = std::hypot(b[j].x_m - b[i].x_m, b[j].y_m - b[i].y_m, b[j].z_m - b[i].z_m);
        if (d > c.underwater.ranging.range_m) continue;
        const Sampled s =
            sample_segment(shapes, {b[i].x_m, b[i].y_m, b[i].z_m}, {b[j].x_m, b[j].y_m, b[j].z_m});
        if (s == Sampled::kGrazing) {
          ++grazing;
          continue;
        }
        hidden += s == Sampled::kBlocked;
        visible += s == Sampled::kFree;
        EXPECT_EQ(got.count(static_cast<int>(j)), s == Sampled::kFree ? 1u : 0u)
            << "seed " << seed << " " << i << "-" << j;
      }
    }
    EXPECT_GT(hidden, 20) << "seed " << seed;
    EXPECT_GT(visible, 100) << "seed " << seed;
    EXPECT_LT(grazing, 5) << "seed " << seed;
  }
}

// --- line_of_sight: false reads what the code before it read ----------------------------------

void mix(uint64_t& h, uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  h *= 0x100000001B3ULL;
}
void mixd(uint64_t& h, double v) { mix(h, std::bit_cast<uint64_t>(v)); }

// Every reading of every robot at every step of a run driven by the readings (forward, turn
// away from near IR hits, claim a target heard within 0.5 m), and the final state's hash.
uint64_t trace(const ScenarioConfig& c, uint64_t seed, int steps) {
  const Scenario sc = build_scenario(c, seed);
  WorldState state = init_state(sc);
  BeaconSet beacons = make_beacons(sc);
  Rng rng = Rng::for_stream(seed, "test/trace");
  std::vector<SensorFrame> out;
  std::vector<BodyCommand> commands(sc.robot_starts.size());
  uint64_t h = 0;
  for (int k = 0; k < steps; ++k) {
    sense_all(sc, state, beacons, out);
    for (size_t i = 0; i < out.size(); ++i) {
      const SensorFrame& r = out[i];
      for (double d : r.ir_ranges_m) mixd(h, d);
      for (const auto& nb : r.neighbours) {
        mix(h, static_cast<uint64_t>(nb.id));
        mixd(h, nb.range_m);
        mixd(h, nb.bearing_rad);
        mixd(h, nb.elevation_rad);
      }
      for (const auto& bc : r.beacons) {
        mix(h, static_cast<uint64_t>(bc.target_id));
        mixd(h, bc.range_m);
        mixd(h, bc.bearing_rad);
        mixd(h, bc.elevation_rad);
        mix(h, bc.repelling);
        if (!bc.repelling && bc.range_m < 0.5) {
          const BodyState& me = state.bodies[i];
          beacons.claim(static_cast<int32_t>(i), bc.target_id, me.x_m, me.y_m, me.z_m,
                        state.step, state.time_s, 1e9);
        }
      }
      mixd(h, r.clearance_below_m);
      const double front = std::min(r.ir_ranges_m[0], r.ir_ranges_m[1]);
      commands[i] = {front < 0.2 ? 0.0 : 0.5, front < 0.2 ? 2.0 : rng.uniform(-1, 1), 0.0, false};
    }
    step(sc, state, commands);
  }
  mix(h, state_hash(state));
  mix(h, beacon_hash(beacons));
  return h;
}

ScenarioConfig golden_planar() {
  ScenarioConfig c;
  c.robot_count = 60;
  c.target_count = 10;
  c.robots_clear_of_targets = false;
  c.neighbours.range_noise_stddev_m = 0.01;
  c.neighbours.bearing_noise_stddev_rad = 0.02;
  c.neighbours.line_of_sight = false;
  c.targets.line_of_sight = false;
  return c;
}

ScenarioConfig golden_wet() {
  ScenarioConfig c;
  c.underwater.enabled = true;
  c.robot_count = 8;
  c.target_count = 6;
  c.obstacles.count = 12;
  c.ir.max_range_m = 2.0;
  c.targets.sensing_range_m = 1.5;
  c.underwater.ranging.update_period_s = 0.1;
  c.underwater.ranging.line_of_sight = false;
  c.targets.line_of_sight = false;
  return c;
}

// The hashes of the same traces by the code before line of sight (main at e75f071, where no
// line_of_sight field existed: sensing through everything), from a copy of trace() without
// the line_of_sight lines linked against that commit's world library.
TEST(LineOfSight, OffReadsBitForBitWhatTheCodeBeforeItRead) {
  EXPECT_EQ(trace(golden_planar(), 7, 400), 0xf8f819c0be8086f9ULL);
  EXPECT_EQ(trace(golden_wet(), 7, 150), 0x5413c827590398dcULL);
  // On, the same runs differ: the check can fail.
  ScenarioConfig planar = golden_planar();
  planar.neighbours.line_of_sight = true;
  EXPECT_NE(trace(planar, 7, 400), trace(golden_planar(), 7, 400));
}

}  // namespace
}  // namespace levyswarm::world
