#include "levyswarm/agents/potential_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace levyswarm::agents {

std::string_view to_string(FieldNeighbours n) {
  return n == FieldNeighbours::kNearest ? "nearest" : "all";
}

FieldNeighbours field_neighbours_from_string(std::string_view name) {
  for (FieldNeighbours n : {FieldNeighbours::kAll, FieldNeighbours::kNearest})
    if (name == to_string(n)) return n;
  throw std::invalid_argument("unknown field neighbours '" + std::string(name) +
                              "' (allowed: all, nearest)");
}

std::string_view to_string(AfterField a) {
  return a == AfterField::kResumeStep ? "resume_step" : "fresh_step";
}

AfterField after_field_from_string(std::string_view name) {
  for (AfterField a : {AfterField::kFreshStep, AfterField::kResumeStep})
    if (name == to_string(a)) return a;
  throw std::invalid_argument("unknown after-field rule '" + std::string(name) +
                              "' (allowed: fresh_step, resume_step)");
}

double repulsive_potential(double rho_m, const PotentialFieldParams& p) {
  if (!(rho_m <= p.rho0_m)) return 0.0;
  const double rho = std::max(rho_m, p.rho_min_m);
  const double d = 1.0 / rho - 1.0 / p.rho0_m;
  return 0.5 * p.k_rep * d * d;
}

Eigen::Vector3d repulsive_force(const Eigen::Vector3d& offset_m, const PotentialFieldParams& p) {
  const double rho_true = offset_m.norm();
  if (!(rho_true <= p.rho0_m) || rho_true == 0.0) return Eigen::Vector3d::Zero();
  const double rho = std::max(rho_true, p.rho_min_m);
  const double magnitude = p.k_rep * (1.0 / rho - 1.0 / p.rho0_m) / (rho * rho);
  return magnitude * (offset_m / rho_true);
}

double field_speed_mps(double force_n, const PotentialFieldParams& p, double max_speed_mps) {
  if (!(force_n > 0.0)) return 0.0;
  return std::min(max_speed_mps, p.min_speed_mps + p.mobility_mps_per_n * force_n);
}

Eigen::Vector3d offset_from_reading(const NeighbourReading& n) {
  // The neighbour is at range r along (bearing, elevation); q - q_neighbour points back.
  const double ce = std::cos(n.elevation_rad);
  return -n.range_m * Eigen::Vector3d(ce * std::cos(n.bearing_rad), ce * std::sin(n.bearing_rad),
                                      std::sin(n.elevation_rad));
}

Eigen::Vector3d total_repulsive_force(std::span<const NeighbourReading> neighbours,
                                      const PotentialFieldParams& p) {
  auto usable = [](const NeighbourReading& n) {
    return std::isfinite(n.range_m) && std::isfinite(n.bearing_rad) &&
           std::isfinite(n.elevation_rad) && n.range_m >= 0.0;
  };
  double nearest_m = std::numeric_limits<double>::infinity();
  if (p.neighbours == FieldNeighbours::kNearest)
    for (const auto& n : neighbours)
      if (usable(n)) nearest_m = std::min(nearest_m, n.range_m);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const auto& n : neighbours) {
    if (!usable(n)) continue;
    if (p.neighbours == FieldNeighbours::kNearest && n.range_m != nearest_m) continue;
    total += repulsive_force(offset_from_reading(n), p);
  }
  return total;
}

}  // namespace levyswarm::agents
