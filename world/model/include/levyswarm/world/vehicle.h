#pragma once
// The underwater vehicle and water as plain config (STYLE item 6): part of the scenario model,
// which a brain's process reads without the physics engine (world/model links no Bullet). The
// physics that uses them is underwater.h.

#include <array>
#include <string>

namespace levyswarm::world {

/// Shape of a vehicle's hull, used for collisions and for the submerged fraction at the surface.
enum class HullShape {
  kBox,       ///< length_m x width_m x height_m along body x, y, z
  kSphere,    ///< diameter length_m
  kCylinder,  ///< axis along body x: length length_m, diameter width_m
};

/// Thrusters as three generalised forces (surge force, heave force, yaw torque), each a
/// first-order lag toward a velocity controller's demand, clamped to its limit: a command is a
/// request the thrusters can refuse, not a teleport.
struct ThrusterConfig {
  double max_surge_n = 10.0;      ///< largest surge force, forward or back, in newtons
  double max_heave_n = 8.0;       ///< largest heave force, up or down, in newtons
  double max_yaw_nm = 1.0;        ///< largest yaw torque, in newton metres
  double response_time_s = 0.1;   ///< time constant of the thrust's lag, in seconds (>= 0)
  /// Demand = damping at the commanded velocity + speed_gain x effective mass x velocity error
  /// (the same for yaw with inertia), in 1/s.
  double speed_gain_per_s = 4.0;
};

/// A vehicle: rigid-body and hydrodynamic coefficients (Fossen's notation, all magnitudes >= 0).
/// Axis order of the 6-vectors: surge, sway, heave, roll, pitch, yaw (body frame).
struct VehicleConfig {
  std::string name = "swarm-auv";
  HullShape hull = HullShape::kCylinder;
  double length_m = 0.30;  ///< hull extent along body x (a sphere's diameter), in metres
  double width_m = 0.09;   ///< hull extent along body y (a cylinder's diameter), in metres
  double height_m = 0.09;  ///< hull extent along body z (boxes only), in metres
  double mass_kg = 2.0;    ///< rigid-body mass, in kilograms
  /// Displaced volume when fully submerged, in cubic metres (2.0 / 1025: neutral in sea water).
  double volume_m3 = 2.0 / 1025.0;
  /// Rigid-body principal moments of inertia about the centre of gravity, in kg m^2.
  std::array<double, 3> inertia_kgm2 = {0.0020, 0.0160, 0.0160};
  /// Centre of buoyancy relative to the centre of gravity, body frame, in metres.
  std::array<double, 3> cob_m = {0.0, 0.0, 0.015};
  /// Added mass -X_udot, -Y_vdot, -Z_wdot (kg) and -K_pdot, -M_qdot, -N_rdot (kg m^2).
  std::array<double, 6> added_mass = {0.2, 2.0, 2.0, 0.0, 0.015, 0.015};
  /// Linear damping -X_u, -Y_v, -Z_w (N s/m) and -K_p, -M_q, -N_r (N m s/rad).
  std::array<double, 6> linear_damping = {2.0, 4.0, 4.0, 0.02, 0.05, 0.05};
  /// Quadratic damping -X_|u|u, ... (N s^2/m^2) and -K_|p|p, ... (N m s^2/rad^2).
  std::array<double, 6> quadratic_damping = {2.6, 14.0, 14.0, 0.01, 0.1, 0.1};
  ThrusterConfig thrusters;

  /// Throws std::invalid_argument naming the field (prefix + field) and its allowed range.
  void validate(const std::string& prefix = "vehicle.") const;
};

/// The default small swarm AUV (0.3 m torpedo, 2 kg, neutrally buoyant in sea water, centre of
/// buoyancy 1.5 cm above the centre of gravity).
VehicleConfig swarm_auv();

/// The BlueROV2 Heavy: coefficients of von Benzon, Sorensen, Uth, Ouerghi, Zarnegar, Gorski,
/// "An Open-Source Benchmark Simulator: Control of a BlueROV2 Underwater Robot", J. Mar. Sci.
/// Eng. 10(12), 1898 (2022), doi:10.3390/jmse10121898, parameter table of the appendix (for
/// fresh water, rho = 1000 kg/m^3, g = 9.82 m/s^2). Thrust limits are ours (four horizontal and
/// four vertical T200 thrusters, about 40 N each at 16 V, derated).
VehicleConfig bluerov2_heavy();

/// Water current: a uniform part plus an optional first-order Gauss-Markov part per horizontal
/// axis, v[k+1] = a v[k] + stddev sqrt(1 - a^2) n[k], a = exp(-dt / time), n ~ N(0, 1) from the
/// world's stream "world/current". Uniform over the volume; irrotational.
struct CurrentConfig {
  std::array<double, 3> uniform_mps = {0.0, 0.0, 0.0};  ///< world frame, in m/s
  double gauss_markov_stddev_mps = 0.0;  ///< stationary standard deviation, in m/s (0 = off)
  double gauss_markov_time_s = 60.0;     ///< correlation time, in seconds
};

struct WaterConfig {
  double density_kgpm3 = 1025.0;  ///< sea water, in kg/m^3
  double gravity_mps2 = 9.81;     ///< in m/s^2
  CurrentConfig current;
  int substeps = 8;               ///< physics substeps per step, >= 1

  void validate(const std::string& prefix = "water.") const;
};

}  // namespace levyswarm::world
