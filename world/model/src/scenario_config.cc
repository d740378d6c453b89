#include "levyswarm/world/scenario_config.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace levyswarm::world {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void fail(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream out;
  out << "scenario config: " << field << " = " << value << " is out of range: " << allowed;
  throw std::invalid_argument(out.str());
}

void require(bool ok, const std::string& field, double value, const std::string& allowed) {
  if (!ok) fail(field, value, allowed);
}

void validate_obstacle(const Obstacle& o, const std::string& name) {
  require(std::isfinite(o.x_m), name + ".x_m", o.x_m, "must be finite");
  require(std::isfinite(o.y_m), name + ".y_m", o.y_m, "must be finite");
  require(std::isfinite(o.yaw_rad), name + ".yaw_rad", o.yaw_rad, "must be finite");
  if (o.kind == ShapeKind::kCylinder) {
    require(o.radius_m > 0.0, name + ".radius_m", o.radius_m, "must be > 0");
  } else {
    require(o.half_x_m > 0.0, name + ".half_x_m", o.half_x_m, "must be > 0");
    require(o.half_y_m > 0.0, name + ".half_y_m", o.half_y_m, "must be > 0");
  }
}

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

void validate_underwater(const ScenarioConfig& c) {
  const UnderwaterConfig& u = c.underwater;
  const std::string p = "underwater.";
  try {
    u.vehicle.validate(p + "vehicle.");
    u.water.validate(p + "water.");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("scenario config: ") + e.what());
  }
  require(u.depth_m > 0.0 && u.depth_m <= 10000.0, p + "depth_m", u.depth_m, "must be in (0, 10000]");
  const RangingConfig& r = u.ranging;
  require(r.range_m >= 0.0 && std::isfinite(r.range_m), p + "ranging.range_m", r.range_m, "must be >= 0");
  require(r.range_noise_stddev_m >= 0.0, p + "ranging.range_noise_stddev_m", r.range_noise_stddev_m, "must be >= 0");
  require(r.bearing_noise_stddev_rad >= 0.0, p + "ranging.bearing_noise_stddev_rad",
          r.bearing_noise_stddev_rad, "must be >= 0");
  require(r.elevation_noise_stddev_rad >= 0.0, p + "ranging.elevation_noise_stddev_rad",
          r.elevation_noise_stddev_rad, "must be >= 0");
  require(r.dropout_probability >= 0.0 && r.dropout_probability <= 1.0,
          p + "ranging.dropout_probability", r.dropout_probability, "must be in [0, 1]");
  require(r.update_period_s >= 0.0 && std::isfinite(r.update_period_s), p + "ranging.update_period_s",
          r.update_period_s, "must be >= 0");
  require(u.target_detection_probability >= 0.0 && u.target_detection_probability <= 1.0,
          p + "target_detection_probability", u.target_detection_probability, "must be in [0, 1]");
  require(u.min_rock_height_m > 0.0 && u.min_rock_height_m <= u.max_rock_height_m &&
              u.max_rock_height_m <= u.depth_m,
          p + "min_rock_height_m", u.min_rock_height_m,
          "must satisfy 0 < min_rock_height_m <= max_rock_height_m <= depth_m");
  require(u.min_target_height_m >= 0.0 && u.min_target_height_m <= u.max_target_height_m &&
              u.max_target_height_m <= u.depth_m,
          p + "min_target_height_m", u.min_target_height_m,
          "must satisfy 0 <= min_target_height_m <= max_target_height_m <= depth_m");
  require(u.min_start_depth_m > 0.0 && u.min_start_depth_m <= u.max_start_depth_m &&
              u.max_start_depth_m < u.depth_m,
          p + "min_start_depth_m", u.min_start_depth_m,
          "must satisfy 0 < min_start_depth_m <= max_start_depth_m < depth_m");
  // The planar placement keeps robots robot.radius_m clear of rocks and of each other.
  const VehicleConfig& v = u.vehicle;
  const double reach = v.hull == HullShape::kBox ? 0.5 * std::hypot(v.length_m, v.width_m)
                                                 : 0.5 * std::max(v.length_m, v.width_m);
  require(c.robot.radius_m >= reach, "robot.radius_m", c.robot.radius_m,
          "must be >= the vehicle's horizontal half-extent " + num(reach) + " m underwater");
  for (size_t i = 0; i < c.explicit_targets.size(); ++i)
    require(c.explicit_targets[i].z_m >= -u.depth_m && c.explicit_targets[i].z_m <= 0.0,
            "explicit_targets[" + std::to_string(i) + "].z_m", c.explicit_targets[i].z_m,
            "must be in [-underwater.depth_m, 0]");
  for (size_t i = 0; i < c.explicit_robots.size(); ++i)
    require(c.explicit_robots[i].z_m > -u.depth_m && c.explicit_robots[i].z_m <= 0.0,
            "explicit_robots[" + std::to_string(i) + "].z_m", c.explicit_robots[i].z_m,
            "must be in (-underwater.depth_m, 0] (0: drawn)");
}

void require(bool ok, const std::string& field, const std::string& allowed) {
  if (!ok) throw std::invalid_argument(field + " is out of range: " + allowed);
}

bool positive(double v) { return v > 0.0 && std::isfinite(v); }
bool non_negative(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

void ScenarioConfig::validate() const {
  require(arena.width_m > 0.0 && arena.width_m <= 10000.0, "arena.width_m", arena.width_m,
          "must be in (0, 10000]");
  require(arena.height_m > 0.0 && arena.height_m <= 10000.0, "arena.height_m", arena.height_m,
          "must be in (0, 10000]");
  require(arena.wall_thickness_m > 0.0 && arena.wall_thickness_m <= 100.0,
          "arena.wall_thickness_m", arena.wall_thickness_m, "must be in (0, 100]");

  require(robot.radius_m > 0.0 && robot.radius_m <= 10.0, "robot.radius_m", robot.radius_m,
          "must be in (0, 10]");
  require(robot.max_speed_mps > 0.0 && std::isfinite(robot.max_speed_mps), "robot.max_speed_mps",
          robot.max_speed_mps, "must be > 0 and finite");
  require(robot.max_turn_rate_radps > 0.0 && std::isfinite(robot.max_turn_rate_radps),
          "robot.max_turn_rate_radps", robot.max_turn_rate_radps, "must be > 0 and finite");
  require(robot.wheel_base_m > 0.0 && robot.wheel_base_m <= 10.0, "robot.wheel_base_m",
          robot.wheel_base_m, "must be in (0, 10]");
  require(dt_s > 0.0 && dt_s <= 1.0, "dt_s", dt_s, "must be in (0, 1]");
  // A body that moves at most its radius per step cannot tunnel through another body.
  require(robot.max_speed_mps * dt_s <= robot.radius_m, "robot.max_speed_mps",
          robot.max_speed_mps,
          "must be <= robot.radius_m / dt_s = " + num(robot.radius_m / dt_s) +
              " m/s (no tunnelling)");
  require(max_time_s > 0.0 && std::isfinite(max_time_s), "max_time_s", max_time_s,
          "must be > 0 and finite");

  require(obstacles.count >= 0 && obstacles.count <= 100000, "obstacles.count", obstacles.count,
          "must be in [0, 100000]");
  require(obstacles.min_size_m > 0.0, "obstacles.min_size_m", obstacles.min_size_m, "must be > 0");
  require(obstacles.max_size_m >= obstacles.min_size_m &&
              obstacles.max_size_m < std::min(arena.width_m, arena.height_m),
          "obstacles.max_size_m", obstacles.max_size_m,
          "must be in [obstacles.min_size_m, min(arena.width_m, arena.height_m))");
  require(obstacles.cylinder_fraction >= 0.0 && obstacles.cylinder_fraction <= 1.0,
          "obstacles.cylinder_fraction", obstacles.cylinder_fraction, "must be in [0, 1]");
  require(obstacles.clearance_m >= 2.0 * robot.radius_m, "obstacles.clearance_m",
          obstacles.clearance_m,
          "must be >= 2 * robot.radius_m = " + num(2.0 * robot.radius_m));
  require(obstacles.max_attempts >= 1, "obstacles.max_attempts", obstacles.max_attempts,
          "must be >= 1");

  require(!ir.angles_rad.empty() && ir.angles_rad.size() <= 64, "ir.angles_rad (size)",
          static_cast<double>(ir.angles_rad.size()), "must have 1 to 64 entries");
  for (size_t i = 0; i < ir.angles_rad.size(); ++i) {
    require(std::isfinite(ir.angles_rad[i]), "ir.angles_rad[" + std::to_string(i) + "]",
            ir.angles_rad[i], "must be finite");
  }
  require(ir.aperture_rad >= 0.0 && ir.aperture_rad < 2.0 * kPi, "ir.aperture_rad",
          ir.aperture_rad, "must be in [0, 2 pi)");
  require(ir.rays_per_sensor >= 1 && ir.rays_per_sensor <= 64, "ir.rays_per_sensor",
          ir.rays_per_sensor, "must be in [1, 64]");
  require(ir.max_range_m > 0.0 && ir.max_range_m <= 100.0, "ir.max_range_m", ir.max_range_m,
          "must be in (0, 100]");
  require(ir.noise_stddev_m >= 0.0 && std::isfinite(ir.noise_stddev_m), "ir.noise_stddev_m",
          ir.noise_stddev_m, "must be >= 0");

  require(neighbours.range_m >= 0.0 && neighbours.range_m <= 1000.0, "neighbours.range_m",
          neighbours.range_m, "must be in [0, 1000]");
  require(neighbours.range_noise_stddev_m >= 0.0, "neighbours.range_noise_stddev_m",
          neighbours.range_noise_stddev_m, "must be >= 0");
  require(neighbours.bearing_noise_stddev_rad >= 0.0, "neighbours.bearing_noise_stddev_rad",
          neighbours.bearing_noise_stddev_rad, "must be >= 0");
  require(targets.sensing_range_m > 0.0 && targets.sensing_range_m <= 1000.0,
          "targets.sensing_range_m", targets.sensing_range_m, "must be in (0, 1000]");
  require(targets.pheromone_radius_m >= 0.0 && targets.pheromone_radius_m <= 10000.0,
          "targets.pheromone_radius_m", targets.pheromone_radius_m, "must be in [0, 10000]");
  require(targets.pheromone_half_life_s >= 0.0 && std::isfinite(targets.pheromone_half_life_s),
          "targets.pheromone_half_life_s", targets.pheromone_half_life_s, "must be >= 0");
  require(targets.regrow_s == 0.0 || (targets.regrow_s >= dt_s && targets.regrow_s <= 1e9),
          "targets.regrow_s", targets.regrow_s, "must be 0 (targets do not regrow) or in [dt_s, 1e9]");

  require(robot_count >= 1 && robot_count <= 1000000, "robot_count", robot_count,
          "must be in [1, 1000000]");
  require(target_count >= 0 && target_count <= 100000, "target_count", target_count,
          "must be in [0, 100000]");
  require(explicit_robots.size() <= static_cast<size_t>(robot_count), "explicit_robots (size)",
          static_cast<double>(explicit_robots.size()), "must be <= robot_count");
  require(target_patches.count >= 0 && target_patches.count <= 100000, "target_patches.count",
          target_patches.count, "must be in [0, 100000]");
  require(target_patches.radius_m > 0.0 && std::isfinite(target_patches.radius_m),
          "target_patches.radius_m", target_patches.radius_m, "must be > 0 and finite");
  require(explicit_targets.size() <= static_cast<size_t>(target_count), "explicit_targets (size)",
          static_cast<double>(explicit_targets.size()), "must be <= target_count");
  for (size_t i = 0; i < explicit_obstacles.size(); ++i) {
    validate_obstacle(explicit_obstacles[i], "explicit_obstacles[" + std::to_string(i) + "]");
  }
  for (size_t i = 0; i < explicit_targets.size(); ++i) {
    const Point3& t = explicit_targets[i];
    const std::string name = "explicit_targets[" + std::to_string(i) + "]";
    require(t.x_m >= 0.0 && t.x_m <= arena.width_m, name + ".x_m", t.x_m,
            "must be in [0, arena.width_m]");
    require(t.y_m >= 0.0 && t.y_m <= arena.height_m, name + ".y_m", t.y_m,
            "must be in [0, arena.height_m]");
    require(std::isfinite(t.z_m), name + ".z_m", t.z_m, "must be finite");
  }
  if (underwater.enabled) validate_underwater(*this);
  for (size_t i = 0; i < explicit_robots.size(); ++i) {
    const Pose2& p = explicit_robots[i];
    const std::string name = "explicit_robots[" + std::to_string(i) + "]";
    require(p.x_m >= robot.radius_m && p.x_m <= arena.width_m - robot.radius_m, name + ".x_m",
            p.x_m, "must be in [robot.radius_m, arena.width_m - robot.radius_m]");
    require(p.y_m >= robot.radius_m && p.y_m <= arena.height_m - robot.radius_m, name + ".y_m",
            p.y_m, "must be in [robot.radius_m, arena.height_m - robot.radius_m]");
    require(std::isfinite(p.yaw_rad), name + ".yaw_rad", p.yaw_rad, "must be finite");
  }
}

void VehicleConfig::validate(const std::string& p) const {
  require(positive(length_m) && length_m <= 100.0, p + "length_m", "(0, 100]");
  require(positive(width_m) && width_m <= 100.0, p + "width_m", "(0, 100]");
  require(positive(height_m) && height_m <= 100.0, p + "height_m", "(0, 100]");
  require(positive(mass_kg), p + "mass_kg", "> 0");
  require(positive(volume_m3), p + "volume_m3", "> 0");
  for (int i = 0; i < 3; ++i) {
    require(positive(inertia_kgm2[i]), p + "inertia_kgm2[" + std::to_string(i) + "]", "> 0");
    require(std::isfinite(cob_m[i]), p + "cob_m[" + std::to_string(i) + "]", "finite");
  }
  for (int i = 0; i < 6; ++i) {
    const std::string k = "[" + std::to_string(i) + "]";
    require(non_negative(added_mass[i]), p + "added_mass" + k, ">= 0");
    require(non_negative(linear_damping[i]), p + "linear_damping" + k, ">= 0");
    require(non_negative(quadratic_damping[i]), p + "quadratic_damping" + k, ">= 0");
  }
  require(non_negative(thrusters.max_surge_n), p + "thrusters.max_surge_n", ">= 0");
  require(non_negative(thrusters.max_heave_n), p + "thrusters.max_heave_n", ">= 0");
  require(non_negative(thrusters.max_yaw_nm), p + "thrusters.max_yaw_nm", ">= 0");
  require(non_negative(thrusters.response_time_s), p + "thrusters.response_time_s", ">= 0");
  require(non_negative(thrusters.speed_gain_per_s), p + "thrusters.speed_gain_per_s", ">= 0");
}

void WaterConfig::validate(const std::string& p) const {
  require(positive(density_kgpm3), p + "density_kgpm3", "> 0");
  require(non_negative(gravity_mps2), p + "gravity_mps2", ">= 0");
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(current.uniform_mps[i]) && std::abs(current.uniform_mps[i]) <= 10.0,
            p + "current.uniform_mps[" + std::to_string(i) + "]", "[-10, 10] m/s");
  require(non_negative(current.gauss_markov_stddev_mps) && current.gauss_markov_stddev_mps <= 10,
          p + "current.gauss_markov_stddev_mps", "[0, 10] m/s");
  require(positive(current.gauss_markov_time_s), p + "current.gauss_markov_time_s", "> 0");
  require(substeps >= 1 && substeps <= 1000, p + "substeps", "[1, 1000]");
}

VehicleConfig swarm_auv() { return VehicleConfig{}; }

VehicleConfig bluerov2_heavy() {
  VehicleConfig v;
  v.name = "bluerov2-heavy";
  v.hull = HullShape::kBox;
  v.length_m = 0.457;  // Blue Robotics' published frame: 457 x 575 x 254 mm (heavy)
  v.width_m = 0.575;
  v.height_m = 0.254;
  v.mass_kg = 13.5;
  v.volume_m3 = 0.0134;
  v.inertia_kgm2 = {0.26, 0.23, 0.37};
  v.cob_m = {0.0, 0.0, 0.01};  // NED r_b = (0, 0, -0.01): 1 cm above the CG
  v.added_mass = {6.36, 7.12, 18.68, 0.189, 0.135, 0.222};
  v.linear_damping = {13.7, 0.0, 33.0, 0.0, 0.8, 0.0};
  v.quadratic_damping = {141.0, 217.0, 190.0, 1.19, 0.47, 1.5};
  v.thrusters = {80.0, 80.0, 20.0, 0.1, 4.0};
  return v;
}

uint64_t regrow_steps(const ScenarioConfig& config) {
  if (!(config.targets.regrow_s > 0.0)) return 0;
  return static_cast<uint64_t>(std::max(1.0, std::round(config.targets.regrow_s / config.dt_s)));
}

}  // namespace levyswarm::world
