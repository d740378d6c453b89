#include "underwater_world.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "geometry.h"
#include "levyswarm/agents/rng.h"

namespace levyswarm::world::internal {

namespace {

// Streams of (trial seed, robot, step): independent of evaluation order.
Rng stream(uint64_t seed, std::string_view name, int robot, uint64_t step) {
  return Rng(robot_stream_seed(named_stream_seed(seed, name) ^ mix64(step),
                               static_cast<uint32_t>(robot)));
}

}  // namespace

double hull_half_height(const VehicleConfig& v) {
  switch (v.hull) {
    case HullShape::kSphere: return 0.5 * v.length_m;
    case HullShape::kCylinder: return 0.5 * v.width_m;
    case HullShape::kBox: return 0.5 * v.height_m;
  }
  return 0.5 * v.height_m;
}

Underwater::Underwater(const Scenario& sc, std::vector<BodyState>& bodies)
    : sim(sc.config.underwater.water, sc.config.dt_s, sc.seed) {
  const auto& c = sc.config;
  const double depth = c.underwater.depth_m;
  sim.add_static_plane(0, 0, 1, -depth);  // the seabed
  // The arena's walls as planes facing in.
  sim.add_static_plane(1, 0, 0, 0.0);
  sim.add_static_plane(-1, 0, 0, -c.arena.width_m);
  sim.add_static_plane(0, 1, 0, 0.0);
  sim.add_static_plane(0, -1, 0, -c.arena.height_m);
  for (const Obstacle& o : sc.obstacles) {
    const double h = std::min(o.height_m, depth);
    rocks.push_back(make_static_shape(o));
    rock_box.push_back(shape_aabb(rocks.back()));
    rock_bottom_z.push_back(-depth);
    rock_top_z.push_back(-depth + h);
    if (o.kind == ShapeKind::kBox)
      sim.add_static_box(o.x_m, o.y_m, -depth + 0.5 * h, o.half_x_m, o.half_y_m, 0.5 * h, o.yaw_rad);
    else
      sim.add_static_cylinder(o.x_m, o.y_m, -depth + 0.5 * h, o.radius_m, 0.5 * h);
  }
  for (const BodyState& b : bodies) sim.add_body(c.underwater.vehicle, b.x_m, b.y_m, b.z_m, b.yaw_rad);
  copy_bodies(bodies);
  const double period = c.underwater.ranging.update_period_s;
  ranging_period_steps = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(period / c.dt_s)));
  refresh_ranging(sc, 0);
}

void Underwater::copy_bodies(std::vector<BodyState>& bodies) const {
  bodies.resize(static_cast<size_t>(sim.body_count()));
  for (int i = 0; i < sim.body_count(); ++i) {
    const UnderwaterBodyState s = sim.body(i);
    BodyState& b = bodies[i];
    b.x_m = s.position_m[0];
    b.y_m = s.position_m[1];
    b.z_m = s.position_m[2];
    b.yaw_rad = s.yaw_rad;
    b.roll_rad = s.roll_rad;
    b.pitch_rad = s.pitch_rad;
    b.linear_mps = std::cos(s.yaw_rad) * s.velocity_mps[0] + std::sin(s.yaw_rad) * s.velocity_mps[1];
    b.vertical_mps = s.velocity_mps[2];
    b.angular_radps = s.angular_velocity_radps[2];
  }
}

bool Underwater::rock_between(const std::array<double, 3>& a, const std::array<double, 3>& b) const {
  const Aabb2 seg{std::min(a[0], b[0]), std::min(a[1], b[1]), std::max(a[0], b[0]),
                  std::max(a[1], b[1])};
  const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
  for (size_t k = 0; k < rocks.size(); ++k) {
    const Aabb2& r = rock_box[k];
    if (seg.min_x > r.max_x || r.min_x > seg.max_x || seg.min_y > r.max_y || r.min_y > seg.max_y)
      continue;
    double t0, t1;
    if (!segment_interval(rocks[k], a[0], a[1], dx, dy, t0, t1)) continue;
    // z is linear in t: over [t0, t1] above the footprint it spans [min, max] of the ends.
    const double z0 = a[2] + t0 * dz;
    const double z1 = a[2] + t1 * dz;
    if (std::min(z0, z1) <= rock_top_z[k] && std::max(z0, z1) >= rock_bottom_z[k]) return true;
  }
  return false;
}

void Underwater::refresh_ranging(const Scenario& sc, uint64_t step) {
  const RangingConfig& r = sc.config.underwater.ranging;
  const int n = sim.body_count();
  std::vector<UnderwaterBodyState> s(n);
  for (int i = 0; i < n; ++i) s[i] = sim.body(i);
  ranging.resize(n);
  const double r2 = r.range_m * r.range_m;
  for (int i = 0; i < n; ++i) {
    auto& out = ranging[i];
    out.clear();
    Rng rng = stream(sc.seed, "world/ranging", i, step);
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = s[j].position_m[0] - s[i].position_m[0];
      const double dy = s[j].position_m[1] - s[i].position_m[1];
      const double dz = s[j].position_m[2] - s[i].position_m[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 > r2) continue;
      // Every draw is taken whether or not it is used, so one dropout does not shift the rest.
      const double drop = rng.uniform01();
      const double nr = rng.normal(), nb = rng.normal(), ne = rng.normal();
      if (drop < r.dropout_probability) continue;
      if (r.line_of_sight && rock_between(s[i].position_m, s[j].position_m)) continue;
      NeighbourReading m;
      m.id = j;
      m.range_m = std::max(0.0, std::sqrt(d2) + r.range_noise_stddev_m * nr);
      m.bearing_rad = wrap_angle(std::atan2(dy, dx) - s[i].yaw_rad + r.bearing_noise_stddev_rad * nb);
      m.elevation_rad = std::clamp(std::atan2(dz, std::hypot(dx, dy)) + r.elevation_noise_stddev_rad * ne,
                                   -0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
      out.push_back(m);
    }
  }
}

std::unique_ptr<Backend> Underwater::copy_for(const std::vector<BodyState>&) const {
  throw std::logic_error("an underwater WorldState cannot be copied (Bullet's contact caches)");
}

void Underwater::step(const Scenario& sc, WorldState& state, std::span<const BodyCommand> commands) {
  const int n = sim.body_count();
  for (int i = 0; i < n; ++i) {
    ThrustRequest q;
    if (static_cast<size_t>(i) < commands.size() && !commands[i].held) {
      const BodyCommand& c = commands[i];
      if (std::isfinite(c.linear_mps) && std::isfinite(c.angular_radps) &&
          std::isfinite(c.vertical_mps)) {
        q = {c.linear_mps, c.vertical_mps, c.angular_radps, true};
      } else {
        ++state.counters.rejected_commands;
      }
    }
    sim.set_request(i, q);
  }
  sim.step();
  copy_bodies(state.bodies);
  ++state.step;
  state.time_s = static_cast<double>(state.step) * sc.config.dt_s;
  if (state.step % ranging_period_steps == 0) refresh_ranging(sc, state.step);
}

void Underwater::sense_all(const Scenario& sc, const WorldState& state, const BeaconSet& beacons,
                           std::vector<SensorFrame>& out, int) const {
  out.resize(state.bodies.size());
  for (size_t i = 0; i < state.bodies.size(); ++i)
    sense(sc, state, beacons, static_cast<int>(i), out[i]);
}

void Underwater::sense(const Scenario& sc, const WorldState& state, const BeaconSet& beacons,
                       int robot, SensorFrame& out) const {
  const auto& c = sc.config;
  const BodyState& b = state.bodies[robot];
  out.ir_max_range_m = c.ir.max_range_m;
  out.step = state.step;
  out.time_s = state.time_s;
  Rng rng = stream(sc.seed, "world/underwater_sensing", robot, state.step);

  // Obstacle sonar: level rays at the IR layout's angles, measured from the rim.
  const std::array<double, 3> p = {b.x_m, b.y_m, b.z_m};
  const double rim = c.robot.radius_m;
  const int rays = c.ir.rays_per_sensor;
  out.ir_ranges_m.resize(c.ir.angles_rad.size());
  for (size_t k = 0; k < c.ir.angles_rad.size(); ++k) {
    double best = c.ir.max_range_m;
    for (int j = 0; j < rays; ++j) {
      const double offset =
          rays == 1 ? 0.0 : c.ir.aperture_rad * (static_cast<double>(j) / (rays - 1) - 0.5);
      const double a = b.yaw_rad + c.ir.angles_rad[k] + offset;
      const double hit = sim.ray_cast(p, {std::cos(a), std::sin(a), 0.0}, rim + c.ir.max_range_m, robot);
      best = std::min(best, std::max(0.0, hit - rim));
    }
    if (c.ir.noise_stddev_m > 0.0)
      best = std::clamp(best + c.ir.noise_stddev_m * rng.normal(), 0.0, c.ir.max_range_m);
    out.ir_ranges_m[k] = best;
  }

  out.neighbours = ranging[robot];

  // Targets: an unfound one is detected with a probability within the sensing radius if no
  // rock hides it (line_of_sight); a found one's pheromone (radio) is heard within its fading
  // radius through rock. One draw per unfound target in range, in id order, hidden or not.
  out.beacons.clear();
  for (const Target& t : beacons.targets()) {
    const double dx = t.x_m - b.x_m, dy = t.y_m - b.y_m, dz = t.z_m - b.z_m;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double radius =
        t.found ? pheromone_radius(t.repel_radius_m, t.found_at_s, state.time_s,
                                   c.targets.pheromone_half_life_s)
                : c.targets.sensing_range_m;
    if (d > radius) continue;
    if (!t.found && !(rng.uniform01() < c.underwater.target_detection_probability)) continue;
    if (!t.found && c.targets.line_of_sight && rock_between(p, {t.x_m, t.y_m, t.z_m})) continue;
    BeaconReading r;
    r.target_id = t.id;
    r.range_m = d;
    r.bearing_rad = wrap_angle(std::atan2(dy, dx) - b.yaw_rad);
    r.elevation_rad = std::atan2(dz, std::hypot(dx, dy));
    r.repelling = t.found;
    out.beacons.push_back(r);
  }

  const double half = hull_half_height(c.underwater.vehicle);
  const double reach = c.underwater.depth_m + 1.0;
  out.clearance_below_m = std::max(0.0, sim.ray_cast(p, {0.0, 0.0, -1.0}, reach, robot) - half);
  out.clearance_above_m = std::max(0.0, -b.z_m - half);
}

}  // namespace levyswarm::world::internal
