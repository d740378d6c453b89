#pragma once
// Khatib's repulsive potential between robots (paper eqs. 6-8, with the slips of eq. 8 fixed as
// PAPER-NOTES "Potential field" explains).

#include <span>

#include <Eigen/Core>

#include "levyswarm/agents/sensor_frame.h"

namespace levyswarm::agents {

struct PotentialFieldParams {
  bool enabled = true;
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

/// Sum of the forces of every neighbour within rho_0; readings with a non-finite or negative
/// range are ignored.
Eigen::Vector3d total_repulsive_force(std::span<const NeighbourReading> neighbours,
                                      const PotentialFieldParams& p);

}  // namespace levyswarm::agents
