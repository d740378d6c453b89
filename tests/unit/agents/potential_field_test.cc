#include "levyswarm/agents/potential_field.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace levyswarm::agents {
namespace {

PotentialFieldParams params() {
  PotentialFieldParams p;
  p.k_rep = 0.7;
  p.rho0_m = 1.5;
  p.rho_min_m = 0.01;
  return p;
}

// U as a function of the robot's position q with one neighbour at the origin.
double potential_at(const Eigen::Vector3d& q, const PotentialFieldParams& p) {
  return repulsive_potential(q.norm(), p);
}

TEST(PotentialField, ZeroBeyondInfluenceAndContinuousAtIt) {
  const auto p = params();
  EXPECT_EQ(repulsive_potential(1.5000001, p), 0.0);
  EXPECT_EQ(repulsive_potential(10.0, p), 0.0);
  EXPECT_NEAR(repulsive_potential(1.5, p), 0.0, 1e-15);
  EXPECT_NEAR(repulsive_potential(1.4999, p), 0.0, 1e-8);
  EXPECT_EQ(repulsive_force({1.6, 0.0, 0.0}, p), Eigen::Vector3d::Zero());
  EXPECT_EQ(repulsive_force({0.0, 0.0, 0.0}, p), Eigen::Vector3d::Zero());
}

TEST(PotentialField, KhatibFormAtAKnownPoint) {
  const auto p = params();
  // rho = 0.5: U = 1/2 0.7 (2 - 2/3)^2, |F| = 0.7 (2 - 2/3) / 0.25.
  EXPECT_NEAR(repulsive_potential(0.5, p), 0.5 * 0.7 * std::pow(2.0 - 1.0 / 1.5, 2), 1e-12);
  const Eigen::Vector3d f = repulsive_force({0.0, 0.5, 0.0}, p);
  EXPECT_NEAR(f.y(), 0.7 * (2.0 - 1.0 / 1.5) / 0.25, 1e-12);
  EXPECT_NEAR(f.x(), 0.0, 1e-15);
}

TEST(PotentialField, ForceIsMinusNumericalGradient) {
  const auto p = params();
  const std::vector<Eigen::Vector3d> points = {
      {0.3, 0.0, 0.0}, {0.2, -0.4, 0.0}, {-0.9, 0.7, 0.0}, {0.1, 0.1, 0.5}, {1.2, 0.5, -0.3}};
  const double h = 1e-6;
  for (const auto& q : points) {
    Eigen::Vector3d grad;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[i] = h;
      grad[i] = (potential_at(q + e, p) - potential_at(q - e, p)) / (2 * h);
    }
    const Eigen::Vector3d f = repulsive_force(q, p);
    EXPECT_LT((f + grad).norm(), 1e-6 * std::max(1.0, f.norm())) << "at " << q.transpose();
    EXPECT_GT(f.dot(q), 0.0) << "repulsive: points away from the neighbour";
  }
}

TEST(PotentialField, ReadingGivesOffsetPointingBackFromNeighbour) {
  NeighbourReading n;
  n.range_m = 2.0;
  n.bearing_rad = std::numbers::pi / 2;  // neighbour to the left
  const Eigen::Vector3d d = offset_from_reading(n);
  EXPECT_NEAR(d.x(), 0.0, 1e-12);
  EXPECT_NEAR(d.y(), -2.0, 1e-12);
  n.elevation_rad = std::numbers::pi / 2;  // directly above
  EXPECT_NEAR(offset_from_reading(n).z(), -2.0, 1e-12);
}

TEST(PotentialField, SumsEveryNeighbourInRangeAndIgnoresOthers) {
  const auto p = params();
  std::vector<NeighbourReading> ns = {{1, 0.5, 0.0, 0.0}, {2, 0.8, 2.0, 0.0}, {3, 3.0, 1.0, 0.0}};
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  for (const auto& n : ns) expected += repulsive_force(offset_from_reading(n), p);
  const Eigen::Vector3d total = total_repulsive_force(ns, p);
  EXPECT_LT((total - expected).norm(), 1e-12);
  EXPECT_GT(total.norm(), repulsive_force(offset_from_reading(ns[0]), p).norm() * 0.1);
  // Beyond rho_0 contributes nothing.
  const Eigen::Vector3d two = total_repulsive_force(std::span(ns).first(2), p);
  EXPECT_LT((two - total).norm(), 1e-15);
}

TEST(PotentialField, NearestTakesTheNearestNeighboursForceAlone) {
  auto p = params();
  p.neighbours = FieldNeighbours::kNearest;
  std::vector<NeighbourReading> ns = {{1, 0.8, 2.0, 0.0}, {2, 0.5, 0.0, 0.0}, {3, 1.2, -1.0, 0.0}};
  const Eigen::Vector3d nearest = repulsive_force(offset_from_reading(ns[1]), p);
  EXPECT_LT((total_repulsive_force(ns, p) - nearest).norm(), 1e-15);
  // The frame's order does not matter; two at exactly the nearest range both push.
  std::swap(ns[0], ns[1]);
  EXPECT_LT((total_repulsive_force(ns, p) - nearest).norm(), 1e-15);
  ns.push_back({4, 0.5, 1.0, 0.0});
  const Eigen::Vector3d both = nearest + repulsive_force(offset_from_reading(ns[3]), p);
  EXPECT_LT((total_repulsive_force(ns, p) - both).norm(), 1e-15);
  // A bad reading is not the nearest.
  ns.push_back({5, std::nan(""), 0.0, 0.0});
  ns.push_back({6, -0.1, 0.0, 0.0});
  EXPECT_LT((total_repulsive_force(ns, p) - both).norm(), 1e-15);
  // Summed over all, the far ones count too.
  p.neighbours = FieldNeighbours::kAll;
  EXPECT_GT((total_repulsive_force(ns, p) - both).norm(), 1e-3);
}

TEST(PotentialField, RuleNamesRoundTrip) {
  for (FieldNeighbours n : {FieldNeighbours::kAll, FieldNeighbours::kNearest})
    EXPECT_EQ(field_neighbours_from_string(to_string(n)), n);
  for (AfterField a : {AfterField::kFreshStep, AfterField::kResumeStep})
    EXPECT_EQ(after_field_from_string(to_string(a)), a);
  EXPECT_THROW(field_neighbours_from_string("sum"), std::invalid_argument);
  EXPECT_THROW(after_field_from_string("resume"), std::invalid_argument);
}

TEST(PotentialField, SymmetricNeighboursCancel) {
  const auto p = params();
  std::vector<NeighbourReading> ns = {{1, 0.6, 0.3, 0.0}, {2, 0.6, 0.3 + std::numbers::pi, 0.0}};
  EXPECT_LT(total_repulsive_force(ns, p).norm(), 1e-12);
}

TEST(PotentialField, BadReadingsAreIgnored) {
  const auto p = params();
  const double nan = std::nan("");
  const double inf = INFINITY;
  std::vector<NeighbourReading> ns = {
      {1, nan, 0.0, 0.0}, {2, 0.5, inf, 0.0}, {3, -0.5, 0.0, 0.0}, {4, 0.5, 0.0, nan}};
  EXPECT_EQ(total_repulsive_force(ns, p), Eigen::Vector3d::Zero());
  // Contact (rho below rho_min) stays finite.
  std::vector<NeighbourReading> touching = {{1, 0.0, 0.0, 0.0}, {2, 1e-9, 1.0, 0.0}};
  EXPECT_TRUE(total_repulsive_force(touching, p).allFinite());
}

TEST(PotentialField, SpeedGrowsWithTheForceWithinTheBodysLimit) {
  PotentialFieldParams p;
  EXPECT_EQ(field_speed_mps(0.0, p, 0.6), 0.0) << "no force, no field routine";
  double last = 0.0;
  for (double f : {1e-6, 0.01, 0.1, 0.3, 0.49}) {
    const double v = field_speed_mps(f, p, 0.6);
    EXPECT_GT(v, last);
    EXPECT_NEAR(v, p.min_speed_mps + p.mobility_mps_per_n * f, 1e-15);
    last = v;
  }
  EXPECT_EQ(field_speed_mps(5.0, p, 0.6), 0.6);
  // A stronger k_rep gives a stronger force at every distance inside rho_0, so a faster retreat.
  PotentialFieldParams strong = p;
  strong.k_rep = 4 * p.k_rep;
  for (double rho : {0.5, 0.8, 0.95}) {
    const Eigen::Vector3d d(rho, 0, 0);
    EXPECT_GE(field_speed_mps(repulsive_force(d, strong).norm(), strong, 0.6),
              field_speed_mps(repulsive_force(d, p).norm(), p, 0.6));
  }
}

}  // namespace
}  // namespace levyswarm::agents
