#include "levyswarm/experiment/experiment_theory.h"

#include <cmath>

#include <gtest/gtest.h>

#include "levyswarm/agents/auto_exponent.h"

namespace levyswarm::experiment {
namespace {

TheoryParams params(double mu, double ratio, int finds) {
  TheoryParams p;
  p.mu = mu;
  p.lambda_over_rv = ratio;
  p.finds = finds;
  p.targets_in_box = 5000;
  return p;
}

double mean_eta_lambda(double mu, double ratio, int finds, int seeds) {
  double sum = 0;
  for (int s = 1; s <= seeds; ++s) sum += simulate_viswanathan(params(mu, ratio, finds), s).eta_lambda;
  return sum / seeds;
}

TEST(Theory, SeededAndDeterministic) {
  const TheoryResult a = simulate_viswanathan(params(2.0, 100, 300), 5);
  const TheoryResult b = simulate_viswanathan(params(2.0, 100, 300), 5);
  const TheoryResult c = simulate_viswanathan(params(2.0, 100, 300), 6);
  EXPECT_EQ(a.flights, b.flights);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_NE(a.distance_m, c.distance_m);
  EXPECT_EQ(a.finds, 300u);
  EXPECT_EQ(a.truncated_flights, a.finds);
  EXPECT_FALSE(a.budget_exhausted);
}

TEST(Theory, StraightFlightsMeetTargetsOncePerMeanFreePath) {
  // mu -> 1: flights are almost never shorter than the distance to the next target, so the
  // path is a straight line, which meets targets at the rate 2 r_v rho = 1 / lambda.
  const double eta_lambda = mean_eta_lambda(1.02, 100, 2000, 2);
  EXPECT_NEAR(eta_lambda, 1.0, 0.06);
}

TEST(Theory, LevyBeatsBrownianForRevisitableTargets) {
  // Viswanathan et al.: for sparse revisitable targets mu ~ 2 is better than Brownian-like
  // mu = 3; both are of order one in units of 1 / lambda.
  const double levy = mean_eta_lambda(2.0, 100, 2000, 4);
  const double brownian = mean_eta_lambda(3.0, 100, 2000, 4);
  EXPECT_GT(levy, brownian * 1.05);
  EXPECT_GT(brownian, 0.3);
  EXPECT_LT(levy, 3.0);
}

TEST(Theory, BudgetEndsATrialAsCensored) {
  TheoryParams p = params(3.0, 1000, 1000000);
  p.max_flights = 1000;
  const TheoryResult r = simulate_viswanathan(p, 1);
  EXPECT_TRUE(r.budget_exhausted);
  EXPECT_EQ(r.flights, 1000u);
}

TEST(Theory, PredictedOptimumAndMeanField) {
  EXPECT_NEAR(agents::unclamped_optimal_mu(100), 2.0 - 1.0 / std::pow(std::log(100.0), 2), 1e-12);
  // The mean-field curve peaks near the predicted optimum (eqs. 4-5 are its approximation).
  double best_mu = 0;
  double best = 0;
  for (double mu = 1.1; mu <= 3.0; mu += 0.01) {
    const double e = mean_field_eta(mu, 1000.0, 1.0);
    if (e > best) {
      best = e;
      best_mu = mu;
    }
  }
  EXPECT_NEAR(best_mu, agents::unclamped_optimal_mu(1000), 0.1);
}

TEST(Theory, RejectsBadParams) {
  EXPECT_THROW(simulate_viswanathan(params(1.0, 100, 10), 1), std::invalid_argument);
  EXPECT_THROW(simulate_viswanathan(params(2.0, 0.5, 10), 1), std::invalid_argument);
}

}  // namespace
}  // namespace levyswarm::experiment
