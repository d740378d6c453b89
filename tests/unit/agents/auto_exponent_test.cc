#include "levyswarm/agents/auto_exponent.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace levyswarm::agents {
namespace {

TEST(AutoExponent, MeanFreePaths) {
  // 8 targets in 400 m^2 and r_v = 1 m: lambda = 1 / (2 * 1 * 0.02) = 25 m.
  EXPECT_NEAR(mean_free_path_2d(8.0 / 400.0, 1.0), 25.0, 1e-12);
  EXPECT_NEAR(mean_free_path_3d(1.0 / 1000.0, 1.0), 1000.0 / M_PI, 1e-9);
  EXPECT_THROW(mean_free_path_2d(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(mean_free_path_2d(1.0, -1.0), std::invalid_argument);
}

TEST(AutoExponent, Equations3To5) {
  // lambda / r_v = e^2: delta = 1/4, mu = 1.75, alpha = 0.75, N = (e^2)^(0.375).
  const ExponentChoice c = optimal_exponent(std::exp(2.0) * 0.5, 0.5);
  EXPECT_NEAR(c.ratio, std::exp(2.0), 1e-12);
  EXPECT_NEAR(c.delta, 0.25, 1e-12);
  EXPECT_NEAR(c.mu, 1.75, 1e-12);
  EXPECT_NEAR(c.alpha, 0.75, 1e-12);
  EXPECT_NEAR(c.mean_flights, std::exp(0.75), 1e-12);
  EXPECT_FALSE(c.clamped);
}

TEST(AutoExponent, TendsToTwoForSparseTargets) {
  const ExponentChoice sparse = optimal_exponent(1.0e6, 1.0);
  EXPECT_NEAR(sparse.delta, 1.0 / std::pow(std::log(1.0e6), 2), 1e-12);
  EXPECT_GT(sparse.mu, 1.99);
  EXPECT_LT(sparse.mu, 2.0);
  EXPECT_GT(optimal_exponent(1000.0, 1.0).mu, optimal_exponent(10.0, 1.0).mu);
}

TEST(AutoExponent, DenseTargetsAreClamped) {
  const ExponentChoice dense = optimal_exponent(1.5, 1.0);
  EXPECT_TRUE(dense.clamped);
  EXPECT_NEAR(dense.mu, kMuMin, 1e-12);
  EXPECT_NEAR(dense.alpha, kMuMin - 1.0, 1e-12);
  EXPECT_THROW(optimal_exponent(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(optimal_exponent(NAN, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace levyswarm::agents
