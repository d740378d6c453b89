#pragma once
// The scenario model: plain config structs with defaults (STYLE item 6), what config/ produces
// from YAML and every process reads, like MuJoCo's const mjModel. It links nothing heavy: a
// brain's process (levyswarm-agent) uses it without the world library or Bullet.
//
// Frame: ENU, metres, radians. The arena's free interior is [0, width_m] x [0, height_m]; the
// walls lie just outside it. A yaw of 0 faces +x; angles grow counter-clockwise.

#include <cstdint>
#include <vector>

#include "levyswarm/world/vehicle.h"

namespace levyswarm::world {

/// The walled rectangle.
struct ArenaConfig {
  double width_m = 20.0;           ///< interior extent along x, in metres
  double height_m = 20.0;          ///< interior extent along y, in metres
  double wall_thickness_m = 0.1;   ///< thickness of each of the four walls, in metres
};

/// Shape of a static obstacle.
enum class ShapeKind { kBox, kCylinder };

/// One static obstacle (also used for the walls). Planar: extruded along z.
struct Obstacle {
  ShapeKind kind = ShapeKind::kBox;
  double x_m = 0.0;           ///< centre x, in metres
  double y_m = 0.0;           ///< centre y, in metres
  double yaw_rad = 0.0;       ///< box orientation, in radians (ignored for cylinders)
  double half_x_m = 0.5;      ///< box half-extent along its own x axis, in metres
  double half_y_m = 0.5;      ///< box half-extent along its own y axis, in metres
  double radius_m = 0.5;      ///< cylinder radius, in metres (ignored for boxes)
  /// Underwater: the rock's height above the seabed, in metres (0: drawn by build_scenario;
  /// ignored in the planar world, where obstacles are extruded).
  double height_m = 0.0;
};

/// Randomly placed obstacles. Sizes are a box's side or a cylinder's diameter.
struct ObstacleConfig {
  int count = 20;                  ///< number of random obstacles, >= 0
  double min_size_m = 0.4;         ///< smallest side / diameter, in metres
  double max_size_m = 2.0;         ///< largest side / diameter, in metres
  double cylinder_fraction = 0.5;  ///< probability that an obstacle is a cylinder, in [0, 1]
  /// Narrowest corridor the placement keeps open between obstacles and walls, in metres
  /// (>= 2 x robot radius). Obstacles that would close the free space are redrawn.
  double clearance_m = 0.6;
  int max_attempts = 200;          ///< draws per obstacle before giving up, >= 1
};

/// A two-wheeled differential-drive body (eq. 9 on a real robot).
struct RobotBodyConfig {
  double radius_m = 0.15;             ///< body radius, in metres
  double max_speed_mps = 0.6;         ///< max linear speed and max wheel speed (k), in m/s
  double max_turn_rate_radps = 3.0;   ///< max commanded turn rate, in rad/s
  double wheel_base_m = 0.25;         ///< distance between the wheels, in metres
};

/// Infra-red range sensors in the manner of Webots' DistanceSensor.
struct IrSensorConfig {
  /// Mount angles, in radians, counter-clockwise from forward (Jasmine layout by default:
  /// 0, 60, 120, 180, -120, -60 degrees). The sensor count is the size of this list.
  std::vector<double> angles_rad = {0.0, 1.0471975511965976, 2.0943951023931953,
                                    3.141592653589793, -2.0943951023931953,
                                    -1.0471975511965976};
  double aperture_rad = 0.5;     ///< full opening angle of a sensor's ray fan, in radians
  int rays_per_sensor = 3;       ///< rays spread evenly over the aperture, >= 1
  double max_range_m = 0.4;      ///< reading when nothing is hit, in metres
  double noise_stddev_m = 0.0;   ///< Gaussian noise on each reading, in metres (0 = none)
};

/// Range and bearing of other robots (a range-and-bearing board; no positions).
struct NeighbourSensorConfig {
  double range_m = 1.5;                  ///< communication range, centre to centre, in metres
  double range_noise_stddev_m = 0.0;     ///< Gaussian noise on each range, in metres
  double bearing_noise_stddev_rad = 0.0; ///< Gaussian noise on each bearing, in radians
  /// true: another robot is sensed only if the segment between the two centres meets no wall
  /// or obstacle (real IR and camera boards do not see through them); other robots never
  /// block. false: sensed through everything (the readings of before this option, bit for bit).
  bool line_of_sight = true;
};

/// Where the drawn targets lie: uniformly over the free space (count 0), or in `count` patches,
/// each a disc of `radius_m` about a centre drawn uniformly over the free space, drawn target j
/// in patch j mod count, uniformly over the disc's free part.
struct TargetPatchConfig {
  int count = 0;          ///< patches, >= 0; 0: no patches
  double radius_m = 2.0;  ///< of each patch, in metres
};

/// Target beacons as heard by a robot.
struct TargetSensorConfig {
  double sensing_range_m = 1.0;     ///< r_v: an unfound target is detected within it, in metres
  /// A found target's repelling signal is heard within it, in metres (wider than r_v).
  double pheromone_radius_m = 3.0;
  /// true: an unfound target is detected only if the segment from the robot's centre to the
  /// target meets no wall or obstacle (underwater: no rock). A found target's pheromone is a
  /// radio message and is heard through everything either way.
  bool line_of_sight = true;
  /// The pheromone's radius halves every half-life after the target is found:
  /// r(t) = pheromone_radius_m * 2^(-(t - found_at) / half_life), in seconds (0: never fades).
  double pheromone_half_life_s = 0.0;
  /// Revisitable targets (Viswanathan's non-destructive search): a found target is findable
  /// again regrow_s after its accepted claim, its pheromone off; every find counts and a trial
  /// runs to max_time_s. In seconds, rounded to physics steps; 0: found once and for all.
  double regrow_s = 0.0;
};

/// A robot's pose in the plane.
struct Pose2 {
  double x_m = 0.0;      ///< in metres
  double y_m = 0.0;      ///< in metres
  double yaw_rad = 0.0;  ///< heading, in radians, counter-clockwise from +x
  /// Underwater: depth of the start, z in metres (0: drawn by build_scenario; ignored in 2D).
  double z_m = 0.0;
};

/// A target position.
struct Point3 {
  double x_m = 0.0;  ///< in metres
  double y_m = 0.0;  ///< in metres
  double z_m = 0.0;  ///< in metres (0 in the planar world)
};

/// Underwater neighbour sensing (acoustic or blue-light ranging): range, bearing and elevation
/// in the robot's level heading frame, with noise, dropouts and a limited update rate.
struct RangingConfig {
  double range_m = 4.0;                       ///< largest range measured, in metres
  double range_noise_stddev_m = 0.05;         ///< Gaussian noise on each range, in metres
  double bearing_noise_stddev_rad = 0.05;     ///< Gaussian noise on each bearing, in radians
  double elevation_noise_stddev_rad = 0.05;   ///< Gaussian noise on each elevation, in radians
  double dropout_probability = 0.1;           ///< chance a neighbour is missed in an update
  /// A new set of readings every period (every step if shorter than dt); between updates a
  /// robot reads the last set, in seconds.
  double update_period_s = 0.5;
  /// true: a neighbour is ranged only if the 3D segment between the two centres meets no rock
  /// (blue light and high-frequency acoustics are shadowed by rock); other AUVs never block.
  bool line_of_sight = true;
};

/// The 3D underwater world: a water column from the seabed (z = -depth_m) to the surface
/// (z = 0) above the arena's rectangle; obstacles become rocks standing on the seabed. When
/// enabled, the world uses the underwater physics (underwater.h) and sensors; the planar code
/// path is never entered, so 2D results are unchanged.
struct UnderwaterConfig {
  bool enabled = false;
  double depth_m = 10.0;           ///< water depth, in metres
  VehicleConfig vehicle;           ///< every robot's vehicle
  WaterConfig water;
  RangingConfig ranging;
  /// Chance that an unfound target within sensors.targets.sensing_range_m is detected at one
  /// control step (the radius is a 3D distance underwater).
  double target_detection_probability = 0.8;
  double min_rock_height_m = 0.5;  ///< drawn rocks' height above the seabed, in metres
  double max_rock_height_m = 3.0;
  /// Drawn targets lie this far above the seabed, uniformly, in metres.
  double min_target_height_m = 0.1;
  double max_target_height_m = 0.5;
  /// Drawn robots start at a depth (-z) in [min, max], in metres.
  double min_start_depth_m = 1.0;
  double max_start_depth_m = 4.0;
};

/// Everything that defines a trial apart from the seed.
struct ScenarioConfig {
  ArenaConfig arena;
  ObstacleConfig obstacles;
  RobotBodyConfig robot;
  IrSensorConfig ir;
  NeighbourSensorConfig neighbours;
  TargetSensorConfig targets;
  UnderwaterConfig underwater;  ///< disabled: the planar world
  int robot_count = 10;      ///< number of robots, >= 1
  int target_count = 8;      ///< number of targets, >= 0
  TargetPatchConfig target_patches;  ///< how the drawn targets are spread
  double dt_s = 0.032;       ///< fixed physics and sensing step, in seconds
  double max_time_s = 3600;  ///< a run stops after this simulated time, in seconds

  /// Obstacles placed as given, before the random ones (crafted scenes, user layouts).
  std::vector<Obstacle> explicit_obstacles;
  /// The first targets, as given; the rest (up to target_count) are drawn at random.
  std::vector<Point3> explicit_targets;
  /// The first robots' start poses, as given; the rest (up to robot_count) are drawn.
  std::vector<Pose2> explicit_robots;
  /// true: drawn robot start positions lie at least targets.sensing_range_m + 1 cm (centre to
  /// target) from every target, so no target is detected, hence found, at time 0. Explicit
  /// robots are used as given. If the targets' sensing discs leave too little free space,
  /// build_scenario throws std::runtime_error saying so. false: robots may start anywhere free.
  bool robots_clear_of_targets = true;

  /// Throws std::invalid_argument naming the field and its allowed range.
  void validate() const;
};

/// targets.regrow_s in physics steps (rounded to the nearest; 0: targets do not regrow).
uint64_t regrow_steps(const ScenarioConfig& config);

}  // namespace levyswarm::world
