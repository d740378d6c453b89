#pragma once
// Underwater rigid-body physics on Bullet (btDiscreteDynamicsWorld): weight, buoyancy with
// continuous partial submersion, Fossen's linear + quadratic damping D(nu_r) nu_r on the
// velocity relative to the water, added mass folded into mass and inertia, uniform and
// Gauss-Markov currents, and a thruster model with limits. Frame: ENU, water surface at z = 0,
// z up; body frame x forward, y left, z up. No Bullet header leaks out of this file.
//
// Every force is applied inside every physics substep by Bullet's pre-tick callback, after the
// body's forces are cleared: forces applied once before stepSimulation() would be frozen across
// its substeps (wrong for damping, whose force depends on the substep's velocity).
//
// Left out on purpose (small for slow vehicles, and each a source of instability): Coriolis and
// centripetal terms C(nu), off-diagonal added mass, wave forces.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "levyswarm/agents/rng.h"
#include "levyswarm/world/vehicle.h"

namespace levyswarm::world {

/// Fraction of a hull's displaced volume below the surface, from the fraction s in [0, 1] of
/// its vertical extent that is below it: s for a box, s^2 (3 - 2 s) for a sphere (a cap), and
/// the circular segment's share for a level cylinder. Continuous and non-decreasing in s.
double submerged_volume_fraction(HullShape hull, double s);

/// One body's state, world frame.
struct UnderwaterBodyState {
  std::array<double, 3> position_m = {0, 0, 0};      ///< centre of gravity, in metres
  std::array<double, 4> orientation = {1, 0, 0, 0}; ///< unit quaternion (w, x, y, z)
  std::array<double, 3> velocity_mps = {0, 0, 0};    ///< in m/s
  std::array<double, 3> angular_velocity_radps = {0, 0, 0};  ///< in rad/s
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;   ///< ZYX Euler angles, in radians
  std::array<double, 3> thrust = {0, 0, 0};  ///< surge (N), heave (N), yaw (N m) now applied
  double submerged_fraction = 1.0;           ///< of the displaced volume, in [0, 1]
};

/// What a body's thrusters are asked for: surge (m/s, body x), heave (m/s, world z up) and yaw
/// rate (rad/s). An inactive request switches the thrusters off (the body drifts).
struct ThrustRequest {
  double surge_mps = 0.0;
  double heave_mps = 0.0;
  double yaw_rate_radps = 0.0;
  bool active = false;
};

/// A Bullet world of underwater bodies and static geometry. Deterministic: the same calls in
/// the same order give the same bits (Bullet's solver is sequential here).
class UnderwaterSim {
 public:
  /// dt_s: one step; seed: the world's trial seed (the current's stream derives from it).
  UnderwaterSim(const WaterConfig& water, double dt_s, uint64_t seed);
  ~UnderwaterSim();
  UnderwaterSim(const UnderwaterSim&) = delete;
  UnderwaterSim& operator=(const UnderwaterSim&) = delete;

  /// Adds a body at rest at (x, y, z) with the given yaw, level; returns its index.
  int add_body(const VehicleConfig& vehicle, double x_m, double y_m, double z_m, double yaw_rad);
  /// Static geometry: a box (half extents, turned by yaw about z), a plane n . p = offset.
  void add_static_box(double x_m, double y_m, double z_m, double half_x_m, double half_y_m,
                      double half_z_m, double yaw_rad);
  void add_static_cylinder(double x_m, double y_m, double z_m, double radius_m,
                           double half_height_m);
  void add_static_plane(double nx, double ny, double nz, double offset_m);

  /// Overrides a body's velocity (tests, initial conditions), world frame.
  void set_velocity(int body, const std::array<double, 3>& velocity_mps,
                    const std::array<double, 3>& angular_velocity_radps);
  /// Moves a body to (x, y, z), keeping its orientation and velocity.
  void set_position(int body, double x_m, double y_m, double z_m);
  /// Overrides a body's orientation by ZYX Euler angles, keeping its position.
  void set_orientation(int body, double roll_rad, double pitch_rad, double yaw_rad);
  void set_request(int body, const ThrustRequest& request);

  /// Advances by dt_s: the current's Gauss-Markov part once, then `substeps` Bullet steps.
  void step();

  int body_count() const;
  UnderwaterBodyState body(int i) const;
  const VehicleConfig& vehicle(int i) const;
  /// The current's velocity during the last step, world frame, in m/s.
  std::array<double, 3> current_mps() const;
  /// Buoyant force on body i at its present pose, in newtons (up positive).
  double buoyancy_n(int i) const;
  double time_s() const;
  uint64_t step_count() const;
  double dt_s() const;

  /// Distance from `from` along the unit direction `dir` to the first static or body surface
  /// within max_range_m, ignoring body `ignore` (-1: none); max_range_m if nothing is hit.
  double ray_cast(const std::array<double, 3>& from, const std::array<double, 3>& dir,
                  double max_range_m, int ignore) const;
  /// Number of contact points between bodies and anything, at the last substep.
  int contact_count() const;
  /// Deepest penetration among those contact points, in metres (0 if none).
  double max_penetration_m() const;

  /// Hash of every body's state bits, the thrust lags, the current and the step count.
  uint64_t hash() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace levyswarm::world
