#include "levyswarm/world/scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "geometry.h"
#include "levyswarm/agents/rng.h"
#include "placement.h"

namespace levyswarm::world {
namespace {

constexpr double kPi = std::numbers::pi;
// Cell of the connectivity grid: fine enough for 0.3 m corridors, at most ~1000 cells a side.
constexpr double kMinGridCell_m = 0.05;
constexpr int kMaxGridCells = 1000;
// Gap kept between spawned robots, so that no contact exists at time 0.
constexpr double kSpawnGap_m = 0.01;
constexpr int kSpawnAttempts = 2000;

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

namespace {

std::vector<Obstacle> make_walls(const ArenaConfig& a) {
  const double t = a.wall_thickness_m;
  auto box = [](double x, double y, double hx, double hy) {
    Obstacle o;
    o.kind = ShapeKind::kBox;
    o.x_m = x;
    o.y_m = y;
    o.half_x_m = hx;
    o.half_y_m = hy;
    return o;
  };
  // Each wall spans the corners so the enclosure has no gaps.
  return {box(a.width_m / 2, -t / 2, a.width_m / 2 + t, t / 2),
          box(a.width_m / 2, a.height_m + t / 2, a.width_m / 2 + t, t / 2),
          box(-t / 2, a.height_m / 2, t / 2, a.height_m / 2 + t),
          box(a.width_m + t / 2, a.height_m / 2, t / 2, a.height_m / 2 + t)};
}

Obstacle draw_obstacle(const ScenarioConfig& c, Rng& rng) {
  Obstacle o;
  const ObstacleConfig& oc = c.obstacles;
  double extent;  // bounding radius
  if (rng.uniform01() < oc.cylinder_fraction) {
    o.kind = ShapeKind::kCylinder;
    o.radius_m = rng.uniform(oc.min_size_m, oc.max_size_m) / 2.0;
    extent = o.radius_m;
  } else {
    o.kind = ShapeKind::kBox;
    o.half_x_m = rng.uniform(oc.min_size_m, oc.max_size_m) / 2.0;
    o.half_y_m = rng.uniform(oc.min_size_m, oc.max_size_m) / 2.0;
    o.yaw_rad = rng.uniform(-kPi / 2, kPi / 2);
    extent = std::hypot(o.half_x_m, o.half_y_m);
  }
  // Fully inside the arena, so every obstacle is seen whole.
  const double ex = std::min(extent, c.arena.width_m / 2);
  const double ey = std::min(extent, c.arena.height_m / 2);
  o.x_m = rng.uniform(ex, c.arena.width_m - ex);
  o.y_m = rng.uniform(ey, c.arena.height_m - ey);
  return o;
}

double grid_cell(const ArenaConfig& a) {
  return std::max(kMinGridCell_m, std::max(a.width_m, a.height_m) / kMaxGridCells);
}

// Robots are discs of one radius: a uniform hash of cell >= diameter finds overlaps locally.
class SpawnHash {
 public:
  SpawnHash(double width, double height, double cell)
      : cell_(cell),
        nx_(static_cast<int>(width / cell) + 1),
        ny_(static_cast<int>(height / cell) + 1),
        cells_(static_cast<size_t>(nx_) * ny_) {}

  bool clear(double x, double y, double min_distance, const std::vector<Pose2>& placed) const {
    const int ci = cell_of(x, nx_);
    const int cj = cell_of(y, ny_);
    for (int j = std::max(0, cj - 1); j <= std::min(ny_ - 1, cj + 1); ++j) {
      for (int i = std::max(0, ci - 1); i <= std::min(nx_ - 1, ci + 1); ++i) {
        for (int k : cells_[static_cast<size_t>(j) * nx_ + i]) {
          if (std::hypot(placed[k].x_m - x, placed[k].y_m - y) < min_distance) return false;
        }
      }
    }
    return true;
  }
  void add(double x, double y, int index) {
    cells_[static_cast<size_t>(cell_of(y, ny_)) * nx_ + cell_of(x, nx_)].push_back(index);
  }

 private:
  int cell_of(double v, int n) const {
    return std::clamp(static_cast<int>(v / cell_), 0, n - 1);
  }
  double cell_;
  int nx_, ny_;
  std::vector<std::vector<int>> cells_;
};

double min_static_distance(const std::vector<internal::StaticShape>& shapes, double x, double y) {
  double d = internal::kInf;
  for (const auto& s : shapes) d = std::min(d, internal::signed_distance(s, x, y));
  return d;
}

}  // namespace

namespace {

// The underwater scenario: the planar layout (drawn exactly as in 2D) given depths from a
// stream of its own, so that the planar draws are the same with and without water.
void add_depths(Scenario& sc) {
  const UnderwaterConfig& u = sc.config.underwater;
  Rng rng = Rng::for_stream(sc.seed, "world/underwater");
  for (Obstacle& o : sc.obstacles)
    if (!(o.height_m > 0.0)) o.height_m = rng.uniform(u.min_rock_height_m, u.max_rock_height_m);
  const size_t explicit_targets = sc.config.explicit_targets.size();
  for (size_t i = explicit_targets; i < sc.targets.size(); ++i)
    sc.targets[i].z_m = -u.depth_m + rng.uniform(u.min_target_height_m, u.max_target_height_m);
  const size_t explicit_robots = sc.config.explicit_robots.size();
  for (size_t i = 0; i < sc.robot_starts.size(); ++i) {
    Pose2& p = sc.robot_starts[i];
    if (i >= explicit_robots || p.z_m == 0.0)
      p.z_m = -rng.uniform(u.min_start_depth_m, u.max_start_depth_m);
  }
}

}  // namespace

Scenario build_scenario(const ScenarioConfig& config, uint64_t seed) {
  config.validate();
  Scenario sc;
  sc.config = config;
  sc.seed = seed;
  sc.walls = make_walls(config.arena);

  const ArenaConfig& a = config.arena;
  const double r = config.robot.radius_m;
  const double cell = grid_cell(a);
  // Two grids: one keeps a corridor of clearance_m open, one checks that no pocket a robot
  // could occupy is cut off (a pocket narrower than the clearance could still hold a robot).
  internal::OccupancyGrid corridor(a.width_m, a.height_m, cell, config.obstacles.clearance_m / 2);
  internal::OccupancyGrid body(a.width_m, a.height_m, cell, r);
  std::vector<internal::StaticShape> shapes;
  for (const Obstacle& o : sc.walls) shapes.push_back(internal::make_static_shape(o));
  for (const Obstacle& o : config.explicit_obstacles) {
    sc.obstacles.push_back(o);
    const auto s = internal::make_static_shape(o);
    shapes.push_back(s);
    corridor.block(s);
    body.block(s);
  }
  if (config.obstacles.count > 0 && !(corridor.connected() && body.connected())) {
    throw std::invalid_argument(
        "scenario config: explicit_obstacles already disconnect the free space (or leave a "
        "corridor narrower than obstacles.clearance_m); random obstacles need a connected arena");
  }

  Rng obstacle_rng = Rng::for_stream(seed, "world/obstacles");
  for (int k = 0; k < config.obstacles.count; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < config.obstacles.max_attempts && !placed; ++attempt) {
      const Obstacle o = draw_obstacle(config, obstacle_rng);
      const auto s = internal::make_static_shape(o);
      // Both grids are connected here, so the check needs only the cells the shape takes.
      const std::vector<int> corridor_cells = corridor.block_new(s);
      if (!corridor.still_connected(corridor_cells)) {
        corridor.unblock(corridor_cells);
        continue;
      }
      const std::vector<int> body_cells = body.block_new(s);
      if (!body.still_connected(body_cells)) {
        body.unblock(body_cells);
        corridor.unblock(corridor_cells);
        continue;
      }
      sc.obstacles.push_back(o);
      shapes.push_back(s);
      placed = true;
    }
    if (!placed) {
      throw std::runtime_error("build_scenario: could not place obstacle " + std::to_string(k) +
                               " of " + std::to_string(config.obstacles.count) + " in " +
                               std::to_string(config.obstacles.max_attempts) +
                               " draws without disconnecting the free space (seed " +
                               std::to_string(seed) + ")");
    }
  }

  // Targets: in the connected free space, where a robot's centre can be.
  for (const Point3& t : config.explicit_targets) {
    if (min_static_distance(shapes, t.x_m, t.y_m) < 0.0) {
      throw std::invalid_argument("scenario config: explicit target at (" + num(t.x_m) + ", " +
                                  num(t.y_m) + ") is inside an obstacle");
    }
    sc.targets.push_back(t);
  }
  Rng target_rng = Rng::for_stream(seed, "world/targets");
  // Patches (target_patches): centres first, over the free space; none without patches, so the
  // uniform draws stay the ones of before.
  const TargetPatchConfig& patches = config.target_patches;
  std::vector<Point3> centres;
  while (static_cast<int>(centres.size()) < patches.count) {
    bool placed = false;
    for (int attempt = 0; attempt < kSpawnAttempts && !placed; ++attempt) {
      const double x = target_rng.uniform(0.0, a.width_m);
      const double y = target_rng.uniform(0.0, a.height_m);
      if (!body.free_at(x, y)) continue;
      centres.push_back({x, y, 0.0});
      placed = true;
    }
    if (!placed) throw std::runtime_error("build_scenario: no free space for target patch " +
                                          std::to_string(centres.size()));
  }
  const size_t first_drawn = sc.targets.size();
  while (static_cast<int>(sc.targets.size()) < config.target_count) {
    bool placed = false;
    const Point3* centre =
        centres.empty() ? nullptr : &centres[(sc.targets.size() - first_drawn) % centres.size()];
    for (int attempt = 0; attempt < kSpawnAttempts && !placed; ++attempt) {
      double x, y;
      if (centre) {  // uniform over the disc
        const double rho = patches.radius_m * std::sqrt(target_rng.uniform01());
        const double phi = target_rng.uniform(0.0, 2.0 * std::numbers::pi);
        x = centre->x_m + rho * std::cos(phi);
        y = centre->y_m + rho * std::sin(phi);
        if (x < 0.0 || x > a.width_m || y < 0.0 || y > a.height_m) continue;
      } else {
        x = target_rng.uniform(0.0, a.width_m);
        y = target_rng.uniform(0.0, a.height_m);
      }
      if (!body.free_at(x, y)) continue;
      sc.targets.push_back({x, y, 0.0});
      placed = true;
    }
    if (!placed) {
      throw std::runtime_error("build_scenario: no free space for target " +
                               std::to_string(sc.targets.size()));
    }
  }

  // Robots: discs at least kSpawnGap_m apart and from every static shape.
  SpawnHash hash(a.width_m, a.height_m, 2 * r + kSpawnGap_m);
  const double min_distance = 2 * r + kSpawnGap_m;
  for (const Pose2& p : config.explicit_robots) {
    const int index = static_cast<int>(sc.robot_starts.size());
    if (min_static_distance(shapes, p.x_m, p.y_m) < r) {
      throw std::invalid_argument("scenario config: explicit_robots[" + std::to_string(index) +
                                  "] at (" + num(p.x_m) + ", " + num(p.y_m) +
                                  ") overlaps an obstacle or a wall");
    }
    if (!hash.clear(p.x_m, p.y_m, 2 * r, sc.robot_starts)) {
      throw std::invalid_argument("scenario config: explicit_robots[" + std::to_string(index) +
                                  "] at (" + num(p.x_m) + ", " + num(p.y_m) +
                                  ") overlaps another robot");
    }
    hash.add(p.x_m, p.y_m, index);
    sc.robot_starts.push_back(p);
  }
  // Drawn robots keep out of every target's sensing disc (plus the spawn gap), if asked to.
  const double keep_out = config.targets.sensing_range_m + kSpawnGap_m;
  std::vector<Pose2> target_points;
  for (const Point3& t : sc.targets) target_points.push_back({t.x_m, t.y_m, 0.0});
  // Cells >= keep_out, so a 3 x 3 block of cells holds every target that could be too near;
  // at most 256 x 256 of them (one cell when unused).
  const double extent = std::max(a.width_m, a.height_m);
  SpawnHash target_hash(a.width_m, a.height_m,
                        config.robots_clear_of_targets ? std::max(keep_out, extent / 256.0)
                                                       : extent);
  if (config.robots_clear_of_targets) {
    for (size_t k = 0; k < target_points.size(); ++k) {
      target_hash.add(target_points[k].x_m, target_points[k].y_m, static_cast<int>(k));
    }
  }
  Rng robot_rng = Rng::for_stream(seed, "world/robots");
  while (static_cast<int>(sc.robot_starts.size()) < config.robot_count) {
    const int index = static_cast<int>(sc.robot_starts.size());
    bool placed = false;
    int near_target = 0;  // draws free of obstacles and robots but too near a target
    for (int attempt = 0; attempt < kSpawnAttempts && !placed; ++attempt) {
      const double x = robot_rng.uniform(r, a.width_m - r);
      const double y = robot_rng.uniform(r, a.height_m - r);
      const double yaw = robot_rng.uniform(-kPi, kPi);
      if (!body.free_at(x, y) || !hash.clear(x, y, min_distance, sc.robot_starts)) continue;
      if (config.robots_clear_of_targets && !target_hash.clear(x, y, keep_out, target_points)) {
        ++near_target;
        continue;
      }
      hash.add(x, y, index);
      sc.robot_starts.push_back({x, y, yaw});
      placed = true;
    }
    if (!placed) {
      std::string why = "build_scenario: could not place robot " + std::to_string(index) +
                        " of " + std::to_string(config.robot_count) + " without overlap";
      if (config.robots_clear_of_targets) {
        why += " and at least targets.sensing_range_m + " + num(kSpawnGap_m) + " = " +
               num(keep_out) + " m from every target";
      }
      why += " in " + std::to_string(kSpawnAttempts) +
             " draws: the arena is too crowded for random placement (robots of radius " + num(r) +
             " m, seed " + std::to_string(seed) + ")";
      if (near_target > 0) {
        why += "; " + std::to_string(near_target) + " draws were free but within a target's " +
               "sensing range (" + std::to_string(sc.targets.size()) + " targets): use fewer " +
               "targets or a smaller targets.sensing_range_m, or set robots_clear_of_targets " +
               "to false";
      }
      throw std::runtime_error(why);
    }
  }
  if (config.underwater.enabled) add_depths(sc);
  return sc;
}

}  // namespace levyswarm::world
