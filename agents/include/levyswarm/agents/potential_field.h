#pragma once
// Khatib's repulsive potential between robots (paper eqs. 6-8, with the slips of eq. 8 fixed as
// PAPER-NOTES "Potential field" explains).

#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "levyswarm/agents/sensor_frame.h"

namespace levyswarm::agents {

/// Which neighbours push (docs/experiments.md, "every departure from the paper").
enum class FieldNeighbours : uint8_t {
  kAll,      ///< the forces of every neighbour within rho_0, summed
  kNearest,  ///< the nearest neighbour's alone: eq. 8's rho is one distance
};
/// "all", "nearest".
std::string_view to_string(FieldNeighbours n);
/// Inverse of to_string; throws std::invalid_argument naming the allowed values.
FieldNeighbours field_neighbours_from_string(std::string_view name);

/// What the walk does once the field lets go of a robot it caught walking a step.
enum class AfterField : uint8_t {
  kFreshStep,   ///< a fresh step is drawn: the interrupted one is cut (counted)
  kResumeStep,  ///< the rest of the interrupted step, along the heading the field left
};
/// "fresh_step", "resume_step".
std::string_view to_string(AfterField a);
/// Inverse of to_string; throws std::invalid_argument naming the allowed values.
AfterField after_field_from_string(std::string_view name);

struct PotentialFieldParams {
  bool enabled = true;
  FieldNeighbours neighbours = FieldNeighbours::kAll;
  AfterField after = AfterField::kFreshStep;
  double k_rep = 0.5;   ///< scaling factor k_rep, in N m^3 (force units per (1/m)(1/m^2)); 0: none
  double rho0_m = 1.0;  ///< influence distance rho_0: no force beyond it, in metres
  /// Section IV-A: the robot moves away "within the calculated repulsion force": its speed is
  /// min_speed_mps + mobility x |F|, bounded by the body's speed, in m/s per N.
  double mobility_mps_per_n = 1.0;
  /// Speed when the force is vanishingly small, in m/s: without it the speed falls to 0 as
  /// rho -> rho_0 and a pair of robots would approach rho_0 for ever, never leaving the field.
  double min_speed_mps = 0.1;
  /// Smallest distance used in the formula, in metres: bodies cannot be closer than this and the
  /// field would otherwise be unbounded.
  double rho_min_m = 0.05;
};

/// U = 1/2 k_rep (1/rho - 1/rho_0)^2 for rho <= rho_0, else 0.
double repulsive_potential(double rho_m, const PotentialFieldParams& p);

/// F = -grad U at offset d = q - q_neighbour (metres, 2D or 3D with z = 0):
/// k_rep (1/rho - 1/rho_0) (1/rho^2) d/rho for rho <= rho_0, else 0.
Eigen::Vector3d repulsive_force(const Eigen::Vector3d& offset_m, const PotentialFieldParams& p);

/// Offset q - q_neighbour in the body frame from a range-bearing(-elevation) reading.
Eigen::Vector3d offset_from_reading(const NeighbourReading& n);

/// The speed the field commands for a force of size force_n, bounded by max_speed_mps; 0 when
/// the force is 0 (then the routine is not entered).
double field_speed_mps(double force_n, const PotentialFieldParams& p, double max_speed_mps);

/// The force of the neighbours within rho_0: all of them summed, or (kNearest) the nearest one's
/// (those at exactly the nearest range summed, so the frame's order does not matter); readings
/// with a non-finite or negative range are ignored.
Eigen::Vector3d total_repulsive_force(std::span<const NeighbourReading> neighbours,
                                      const PotentialFieldParams& p);

}  // namespace levyswarm::agents
