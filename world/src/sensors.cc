// The planar world's sensor models (PlanarWorld::sense_all, sense; the underwater ones are in
// underwater_world.cc), and the public entry points that hand a call to the state's engine.
// Other robots come from a cell grid rebuilt per call (a counting sort, O(N));
// walls and obstacles from Bullet's static AABB tree. IR rays, ranges and bearings are then
// exact 2D geometry. Cost per robot grows with the number of bodies in its sensing disc, not
// with the swarm's size. (The grid replaced a btDbvt query per robot over its 3 m sensing box,
// whose node traversal led the profile at 1000 robots.)
//
// Speed without changing a bit: the neighbour scan is branch-free (candidates are written and
// kept by advancing a count), bearings are computed four at a time by a kernel that performs
// fast_atan2's exact operations (geometry.h), and IR rays skip robots that provably cannot
// change a reading. tests/unit/world checks the results against the plain definitions.
//
// Line of sight (sensors.*.line_of_sight): neighbours and unfound targets are kept only if the
// segment between the centres meets no static shape; the candidates are the statics from one
// tree query per robot, each tested by its box before the exact ray cast. Off, the code path
// is the one of before, so readings are the same bits.

#include "levyswarm/world/sensors.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <thread>

#include "levyswarm/agents/rng.h"
#include "physics.h"

namespace levyswarm::world {
namespace {

using internal::Aabb2;
using internal::kInf;

// Ray directions in the body frame, and each sensor's mount direction.
struct IrLayout {
  std::vector<double> mount_cos, mount_sin;  // per sensor
  std::vector<double> ray_cos, ray_sin;      // per sensor x ray
  // Per sensor: outward normals of its fan's two edges (cos, sin), when the fan is narrower
  // than a half-plane; a disc beyond either edge line is missed by every ray of the sensor.
  std::vector<double> left_cos, left_sin, right_cos, right_sin;
  bool fan_test = false;
  int rays = 1;
};

IrLayout make_layout(const IrSensorConfig& ir) {
  IrLayout l;
  l.rays = ir.rays_per_sensor;
  const double half = l.rays == 1 ? 0.0 : 0.5 * ir.aperture_rad;
  l.fan_test = half < 1.5;  // the fan is convex with room to spare (pi / 2 = 1.57)
  for (double a : ir.angles_rad) {
    l.mount_cos.push_back(std::cos(a));
    l.mount_sin.push_back(std::sin(a));
    l.left_cos.push_back(std::cos(a + half + std::numbers::pi / 2));
    l.left_sin.push_back(std::sin(a + half + std::numbers::pi / 2));
    l.right_cos.push_back(std::cos(a - half - std::numbers::pi / 2));
    l.right_sin.push_back(std::sin(a - half - std::numbers::pi / 2));
    for (int k = 0; k < l.rays; ++k) {
      const double offset =
          l.rays == 1 ? 0.0 : ir.aperture_rad * (static_cast<double>(k) / (l.rays - 1) - 0.5);
      l.ray_cos.push_back(std::cos(a + offset));
      l.ray_sin.push_back(std::sin(a + offset));
    }
  }
  return l;
}

// Half-extent of a robot's sensing box: neighbours, or rays reaching another body.
double query_reach(const ScenarioConfig& c) {
  return std::max(c.neighbours.range_m, 2.0 * c.robot.radius_m + c.ir.max_range_m);
}

bool has_noise(const ScenarioConfig& c) {
  return c.ir.noise_stddev_m > 0.0 || c.neighbours.range_noise_stddev_m > 0.0 ||
         c.neighbours.bearing_noise_stddev_rad > 0.0;
}

// The noise stream of (trial seed, robot, step): independent of evaluation order.
Rng noise_rng(uint64_t seed, int robot, uint64_t step) {
  return Rng(robot_stream_seed(named_stream_seed(seed, "world/sensor_noise") ^ mix64(step),
                               static_cast<uint32_t>(robot)));
}

// Robots bucketed by cell (a counting sort by cell, ids ascending in each cell), with their
// positions copied in that order: neighbour scans read contiguous memory. Built once per
// sense_all; exact, since every candidate is then tested by distance.
struct CellGrid {
  double cell = 1.0;
  int nx = 1, ny = 1;
  std::vector<int> start;  // cell c holds order[start[c] .. start[c + 1])
  std::vector<int> order;
  std::vector<double> xs, ys;

  int column(double x) const { return std::clamp(static_cast<int>(x / cell), 0, nx - 1); }
  int row(double y) const { return std::clamp(static_cast<int>(y / cell), 0, ny - 1); }
};

CellGrid make_grid(const Scenario& sc, const WorldState& state, double reach) {
  CellGrid g;
  const double w = sc.config.arena.width_m;
  const double h = sc.config.arena.height_m;
  const int n = static_cast<int>(state.bodies.size());
  // Half the query reach per cell: a query visits ~5 x 5 cells, 30 % less area than 3 x 3.
  g.cell = std::max({reach / 2.0, w / 2048.0, h / 2048.0, 1e-3});
  g.nx = static_cast<int>(w / g.cell) + 1;
  g.ny = static_cast<int>(h / g.cell) + 1;
  std::vector<int> cell_of(n);
  g.start.assign(static_cast<size_t>(g.nx) * g.ny + 1, 0);
  for (int i = 0; i < n; ++i) {
    cell_of[i] = g.row(state.bodies[i].y_m) * g.nx + g.column(state.bodies[i].x_m);
    ++g.start[cell_of[i] + 1];
  }
  for (size_t c = 1; c < g.start.size(); ++c) g.start[c] += g.start[c - 1];
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  g.order.resize(n);
  g.xs.resize(n);
  g.ys.resize(n);
  for (int i = 0; i < n; ++i) {
    const int k = fill[cell_of[i]]++;
    g.order[k] = i;
    g.xs[k] = state.bodies[i].x_m;
    g.ys[k] = state.bodies[i].y_m;
  }
  return g;
}

// Per-thread scratch, reused across calls. Neighbours and IR candidates are kept as
// structure-of-arrays so the bearing kernel reads them four at a time.
struct Scratch {
  std::vector<const btDbvtNode*> stack;
  std::vector<int> nb_id;
  std::vector<double> nb_dx, nb_dy, nb_d2, nb_bearing;
  std::vector<double> close_x, close_y;
  std::vector<double> ray_ox, ray_oy, ray_dx, ray_dy;
  // Line of sight: the statics whose boxes meet this robot's sensing box, with their boxes.
  std::vector<int> blockers;
  std::vector<Aabb2> blocker_box;
};

// Collects the static shapes that could block a segment from (x, y) to a point within `reach`.
void gather_blockers(const internal::Physics& ph, double x, double y, double reach, Scratch& s) {
  s.blockers.clear();
  s.blocker_box.clear();
  query_tree(ph.static_tree(), Aabb2{x - reach, y - reach, x + reach, y + reach}, s.stack,
             [&](int k) {
               s.blockers.push_back(k);
               s.blocker_box.push_back(internal::shape_aabb(ph.statics()[k]));
             });
}

// True if a gathered static blocks the segment (ax, ay) - (bx, by): the segment's box is tested
// against each shape's box first, and the first exact hit ends the search.
bool occluded(const internal::Physics& ph, const Scratch& s, double ax, double ay, double bx,
              double by) {
  const Aabb2 seg{std::min(ax, bx), std::min(ay, by), std::max(ax, bx), std::max(ay, by)};
  for (size_t m = 0; m < s.blockers.size(); ++m) {
    if (!internal::boxes_meet(seg, s.blocker_box[m])) continue;
    if (internal::segment_blocked(ph.statics()[s.blockers[m]], ax, ay, bx, by)) return true;
  }
  return false;
}

void grow(std::vector<double>& v, size_t n) {
  if (v.size() < n) v.resize(n);
}

// One function on purpose (~210 lines, the hottest loop of a run): one grid scan serves the
// neighbours and the IR hits on robots, one gathering of nearby statics serves both lines of
// sight and the rays; split, each part would redo them or take them all as arguments.
void sense_one(const Scenario& sc, const WorldState& state, const internal::Physics& ph,
               const BeaconSet& beacons, const IrLayout& layout, const CellGrid& grid, int i,
               Scratch& s, SensorFrame& out) {
  const ScenarioConfig& c = sc.config;
  const BodyState& me = state.bodies[i];
  const double r = c.robot.radius_m;
  const double max_range = c.ir.max_range_m;
  const double cy = std::cos(me.yaw_rad);
  const double sy = std::sin(me.yaw_rad);

  out.ir_max_range_m = max_range;
  out.step = state.step;
  out.time_s = state.time_s;
  out.beacons.clear();
  const int sensors = static_cast<int>(layout.mount_cos.size());
  out.ir_ranges_m.assign(sensors, max_range);

  // Rays start on the body's surface at their sensor's mount point.
  const int rays = sensors * layout.rays;
  s.ray_ox.resize(rays);
  s.ray_oy.resize(rays);
  s.ray_dx.resize(rays);
  s.ray_dy.resize(rays);
  for (int k = 0; k < sensors; ++k) {
    const double mx = cy * layout.mount_cos[k] - sy * layout.mount_sin[k];
    const double my = sy * layout.mount_cos[k] + cy * layout.mount_sin[k];
    for (int q = 0; q < layout.rays; ++q) {
      const int ray = k * layout.rays + q;
      s.ray_ox[ray] = me.x_m + r * mx;
      s.ray_oy[ray] = me.y_m + r * my;
      s.ray_dx[ray] = cy * layout.ray_cos[ray] - sy * layout.ray_sin[ray];
      s.ray_dy[ray] = sy * layout.ray_cos[ray] + cy * layout.ray_sin[ray];
    }
  }
  auto cast_all = [&](auto&& hit_distance) {
    for (int k = 0; k < sensors; ++k) {
      double best = out.ir_ranges_m[k];
      for (int q = 0; q < layout.rays; ++q) {
        const int ray = k * layout.rays + q;
        best = std::min(best, hit_distance(s.ray_ox[ray], s.ray_oy[ray], s.ray_dx[ray],
                                           s.ray_dy[ray]));
      }
      out.ir_ranges_m[k] = best;
    }
  };

  // Other robots: neighbours within range, IR hits within reach.
  const double ir_reach = r + max_range;       // from our centre to the farthest ray end
  const double ir_centre_reach = ir_reach + r; // centre to centre for an IR hit on a robot
  const double nb2 = c.neighbours.range_m * c.neighbours.range_m;
  const double ir2 = ir_centre_reach * ir_centre_reach;
  const double q = query_reach(c);
  const int i0 = grid.column(me.x_m - q);
  const int i1 = grid.column(me.x_m + q);
  const int row0 = grid.row(me.y_m - q);
  const int row1 = grid.row(me.y_m + q);
  size_t span = 0;
  for (int row = row0; row <= row1; ++row) {
    span += grid.start[row * grid.nx + i1 + 1] - grid.start[row * grid.nx + i0];
  }
  if (s.nb_id.size() < span) s.nb_id.resize(span);
  grow(s.nb_dx, span);
  grow(s.nb_dy, span);
  grow(s.nb_d2, span);
  grow(s.nb_bearing, span);
  grow(s.close_x, span);
  grow(s.close_y, span);
  // Branch-free compaction: every candidate is written, and kept by advancing the count. The
  // scan runs in grid order (cell, then id): deterministic, and no sort needed.
  int neighbours = 0;
  int close = 0;
  for (int row = row0; row <= row1; ++row) {
    const int begin = grid.start[row * grid.nx + i0];
    const int end = grid.start[row * grid.nx + i1 + 1];
    for (int k = begin; k < end; ++k) {
      const int j = grid.order[k];
      const double dx = grid.xs[k] - me.x_m;
      const double dy = grid.ys[k] - me.y_m;
      const double d2 = dx * dx + dy * dy;
      const bool other = j != i;
      s.nb_id[neighbours] = j;
      s.nb_dx[neighbours] = dx;
      s.nb_dy[neighbours] = dy;
      s.nb_d2[neighbours] = d2;
      neighbours += static_cast<int>(other & (d2 <= nb2));
      s.close_x[close] = grid.xs[k];
      s.close_y[close] = grid.ys[k];
      close += static_cast<int>(other & (d2 <= ir2));
    }
  }

  // Line of sight: one tree query per robot gathers the statics near it; with none, nothing
  // is hidden and nothing more is done. Kept neighbours stay in grid order.
  const bool nb_sight = c.neighbours.line_of_sight;
  const bool tg_sight = c.targets.line_of_sight;
  const bool sight = nb_sight || tg_sight;
  if (sight) {
    // The IR rays' reach too: the IR step below then reads this list instead of the tree.
    const double reach = std::max({nb_sight ? c.neighbours.range_m : 0.0,
                                   tg_sight ? c.targets.sensing_range_m : 0.0, ir_reach});
    gather_blockers(ph, me.x_m, me.y_m, reach, s);
  }
  if (nb_sight && !s.blockers.empty()) {
    int kept = 0;
    for (int k = 0; k < neighbours; ++k) {
      const BodyState& other = state.bodies[s.nb_id[k]];
      if (occluded(ph, s, me.x_m, me.y_m, other.x_m, other.y_m)) continue;
      s.nb_id[kept] = s.nb_id[k];
      s.nb_dx[kept] = s.nb_dx[k];
      s.nb_dy[kept] = s.nb_dy[k];
      s.nb_d2[kept] = s.nb_d2[k];
      ++kept;
    }
    neighbours = kept;
  }

  // Bearing of each offset turned into the body frame: already in (-pi, pi].
  internal::body_bearings(cy, sy, s.nb_dx.data(), s.nb_dy.data(), s.nb_bearing.data(),
                          neighbours);
  out.neighbours.resize(neighbours);
  for (int k = 0; k < neighbours; ++k) {
    out.neighbours[k] = {s.nb_id[k], std::sqrt(s.nb_d2[k]), s.nb_bearing[k]};
  }

  // Rays skip a robot that provably cannot change a reading: its disc lies beyond a fan edge
  // line or behind the sensor, or its centre is farther than max_range + r from the mount
  // point. The margin (1 um) is far above the rounding of ray_circle, so a skipped robot would
  // have read > max_range or nothing: the readings are the same bits as without the skip.
  constexpr double kSkipMargin_m = 1e-6;
  const double skip = max_range + r + kSkipMargin_m;
  const double skip2 = skip * skip;
  const double edge = layout.fan_test ? r + kSkipMargin_m : kInf;
  for (int k = 0; k < sensors; ++k) {
    const int first = k * layout.rays;
    const double ox = s.ray_ox[first];
    const double oy = s.ray_oy[first];
    const double ux = cy * layout.mount_cos[k] - sy * layout.mount_sin[k];
    const double uy = sy * layout.mount_cos[k] + cy * layout.mount_sin[k];
    const double lx = cy * layout.left_cos[k] - sy * layout.left_sin[k];
    const double ly = sy * layout.left_cos[k] + cy * layout.left_sin[k];
    const double rx = cy * layout.right_cos[k] - sy * layout.right_sin[k];
    const double ry = sy * layout.right_cos[k] + cy * layout.right_sin[k];
    double best = out.ir_ranges_m[k];
    for (int m = 0; m < close; ++m) {
      const double wx = s.close_x[m] - ox;
      const double wy = s.close_y[m] - oy;
      // Bitwise ors: one well-predicted branch instead of four random ones.
      const bool beyond = (wx * lx + wy * ly > edge) | (wx * rx + wy * ry > edge) |
                          (-(wx * ux + wy * uy) > r + kSkipMargin_m) | (wx * wx + wy * wy > skip2);
      if (beyond) continue;
      for (int ray = first; ray < first + layout.rays; ++ray) {
        best = std::min(best, internal::ray_circle(s.close_x[m], s.close_y[m], r, s.ray_ox[ray],
                                                   s.ray_oy[ray], s.ray_dx[ray], s.ray_dy[ray]));
      }
    }
    out.ir_ranges_m[k] = best;
  }

  // Walls and obstacles.
  const Aabb2 ir_box{me.x_m - ir_reach, me.y_m - ir_reach, me.x_m + ir_reach, me.y_m + ir_reach};
  auto cast_shape = [&](int k) {
    const internal::StaticShape& shape = ph.statics()[k];
    // One distance test spares the rays of a shape whose box is near but not it.
    if (internal::signed_distance(shape, me.x_m, me.y_m) > ir_reach) return;
    cast_all([&](double ox, double oy, double rdx, double rdy) {
      return internal::ray_cast(shape, ox, oy, rdx, rdy);
    });
  };
  if (sight) {
    // The gathered list holds every shape the tree would give for the IR box (and more); the
    // extra ones fail the distance test, and a minimum does not depend on the order.
    for (size_t m = 0; m < s.blockers.size(); ++m) {
      if (internal::boxes_meet(ir_box, s.blocker_box[m])) cast_shape(s.blockers[m]);
    }
  } else {
    query_tree(ph.static_tree(), ir_box, s.stack, cast_shape);
  }

  // Beacons: unfound ones within the sensing range and in sight (when line_of_sight), found
  // ones within their (fading) pheromone radius; the pheromone is radio and passes obstacles.
  const double sensing = c.targets.sensing_range_m;
  const double half_life = c.targets.pheromone_half_life_s;
  const bool hide_targets = tg_sight && !s.blockers.empty();
  for (const Target& t : beacons.targets()) {
    const double dx = t.x_m - me.x_m;
    const double dy = t.y_m - me.y_m;
    const double d2 = dx * dx + dy * dy;
    const double radius =
        t.found ? internal::pheromone_radius(t.repel_radius_m, t.found_at_s, state.time_s, half_life)
                : sensing;
    if (d2 > radius * radius) continue;
    if (!t.found && hide_targets && occluded(ph, s, me.x_m, me.y_m, t.x_m, t.y_m)) continue;
    out.beacons.push_back({.target_id = t.id,
                           .range_m = std::sqrt(d2),
                           .bearing_rad = internal::fast_atan2(cy * dy - sy * dx, cy * dx + sy * dy),
                           .repelling = t.found});
  }

  if (has_noise(c)) {
    Rng rng = noise_rng(sc.seed, i, state.step);
    for (double& range : out.ir_ranges_m) {
      range = std::clamp(range + c.ir.noise_stddev_m * rng.normal(), 0.0, max_range);
    }
    for (NeighbourReading& nb : out.neighbours) {
      nb.range_m = std::max(0.0, nb.range_m + c.neighbours.range_noise_stddev_m * rng.normal());
      const double bearing_noise = c.neighbours.bearing_noise_stddev_rad * rng.normal();
      nb.bearing_rad = internal::wrap_angle(nb.bearing_rad + bearing_noise);
    }
  }
}

}  // namespace

void sense_all(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
               std::vector<SensorFrame>& out, int thread_count) {
  assert(thread_count >= 1);
  state.backend().sense_all(scenario, state, beacons, out, thread_count);
}

void sense(const Scenario& scenario, const WorldState& state, const BeaconSet& beacons,
           int robot_index, SensorFrame& out) {
  assert(robot_index >= 0 && robot_index < static_cast<int>(state.bodies.size()));
  state.backend().sense(scenario, state, beacons, robot_index, out);
}

void internal::PlanarWorld::sense_all(const Scenario& scenario, const WorldState& state,
                                      const BeaconSet& beacons, std::vector<SensorFrame>& out,
                                      int thread_count) const {
  const IrLayout layout = make_layout(scenario.config.ir);
  const CellGrid grid = make_grid(scenario, state, query_reach(scenario.config));
  const int n = static_cast<int>(state.bodies.size());
  out.resize(n);
  auto run = [&](int begin, int end) {
    thread_local Scratch scratch;
    for (int i = begin; i < end; ++i) {
      sense_one(scenario, state, physics_, beacons, layout, grid, i, scratch, out[i]);
    }
  };
  const int threads = std::clamp(thread_count, 1, std::max(1, n));
  if (threads == 1) {
    run(0, n);
    return;
  }
  // Contiguous chunks; each robot's readings depend only on the state, so any split agrees.
  std::vector<std::jthread> workers;
  for (int t = 1; t < threads; ++t) {
    workers.emplace_back(run, n * t / threads, n * (t + 1) / threads);
  }
  run(0, n / threads);
}

void internal::PlanarWorld::sense(const Scenario& scenario, const WorldState& state,
                                  const BeaconSet& beacons, int robot_index,
                                  SensorFrame& out) const {
  const IrLayout layout = make_layout(scenario.config.ir);
  const CellGrid grid = make_grid(scenario, state, query_reach(scenario.config));
  thread_local Scratch scratch;
  sense_one(scenario, state, physics_, beacons, layout, grid, robot_index, scratch, out);
}

BeaconSet make_beacons(const Scenario& scenario) {
  std::vector<Target> targets;
  for (size_t k = 0; k < scenario.targets.size(); ++k) {
    Target t;
    t.id = static_cast<int32_t>(k);
    t.x_m = scenario.targets[k].x_m;
    t.y_m = scenario.targets[k].y_m;
    t.z_m = scenario.targets[k].z_m;
    t.repel_radius_m = scenario.config.targets.pheromone_radius_m;
    targets.push_back(t);
  }
  // Targets on the floor are reached across it; in the water, at their depth too.
  return BeaconSet(targets,
                   scenario.config.underwater.enabled ? ClaimDistance::kSpatial : ClaimDistance::kHorizontal,
                   regrow_steps(scenario.config));
}

}  // namespace levyswarm::world
