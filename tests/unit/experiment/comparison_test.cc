// The comparisons behind the verdicts (comparison.h): hand-computed values; the same values
// against scipy and statsmodels are comparison_scipy_test's.

#include "levyswarm/experiment/comparison.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "levyswarm/experiment/stats.h"

namespace levyswarm::stats {
namespace {

Arm arm(std::vector<double> t, double limit) {
  Arm a;
  a.time = t;
  for (double x : t) a.finished.push_back(x < limit);
  return a;
}

TEST(Comparison, HolmStepsDownAndStaysMonotone) {
  // Sorted 0.01 x 4 = 0.04, 0.03 x 3 = 0.09, 0.04 x 2 = 0.08 -> 0.09 (monotone), 0.5 x 1.
  const std::vector<double> adj = holm_adjust({0.01, 0.04, 0.03, 0.5});
  EXPECT_DOUBLE_EQ(adj[0], 0.04);
  EXPECT_DOUBLE_EQ(adj[1], 0.09);
  EXPECT_DOUBLE_EQ(adj[2], 0.09);
  EXPECT_DOUBLE_EQ(adj[3], 0.5);
  EXPECT_DOUBLE_EQ(holm_adjust({0.6, 0.7})[0], 1.0) << "capped at 1";
  const std::vector<double> with_nan = holm_adjust({0.01, std::nan(""), 0.02});
  EXPECT_TRUE(std::isnan(with_nan[1]));
  EXPECT_DOUBLE_EQ(with_nan[0], 0.02) << "a NaN is not a member of the family";
}

TEST(Comparison, PairedPermutationIsExactOverEverySignFlip) {
  // Pair differences -5, -80, -5, -60 (b censored at 100 twice): of the 16 sign flips only the
  // observed one and its mirror reach |sum| = 150.
  const Arm a = arm({10, 20, 30, 40}, 100);
  const Arm b = arm({15, 100, 35, 100}, 100);
  const PairedRmst r = paired_rmst(a, b, 100, {}, "hand");
  EXPECT_TRUE(r.exact);
  EXPECT_TRUE(r.censoring_at_horizon);
  EXPECT_NEAR(r.p, 2.0 / 16.0, 1e-15);
  EXPECT_DOUBLE_EQ(r.difference, 25.0 - 62.5);
  EXPECT_EQ(r.a_faster, 4);
  EXPECT_EQ(r.b_faster, 0);
  EXPECT_LT(r.ci_low, r.difference);
  EXPECT_GT(r.ci_high, r.difference);
  EXPECT_GE(r.ci_low, -80.0) << "a mean of resampled differences lies within them";
  EXPECT_LE(r.ci_high, -5.0);
}

TEST(Comparison, TheBootstrapIsSeededAndDeterministic) {
  const Arm a = arm({12, 50, 33, 90, 41, 7, 66, 25}, 100);
  const Arm b = arm({30, 100, 20, 100, 60, 9, 70, 80}, 100);
  ResampleSpec spec;
  const PairedRmst one = paired_rmst(a, b, 100, spec, "x");
  const PairedRmst two = paired_rmst(a, b, 100, spec, "x");
  EXPECT_EQ(one.ci_low, two.ci_low);
  EXPECT_EQ(one.ci_high, two.ci_high);
  spec.seed = 2;
  const PairedRmst other = paired_rmst(a, b, 100, spec, "x");
  EXPECT_NE(one.ci_low, other.ci_low) << "another seed, other draws";
  EXPECT_NEAR(one.ci_low, other.ci_low, 5.0) << "but the same interval within Monte Carlo error";
  const PairedRmst renamed = paired_rmst(a, b, 100, {}, "y");
  EXPECT_NE(one.ci_low, renamed.ci_low) << "each comparison draws its own stream";
}

TEST(Comparison, AllCensoredGivesAnHonestIntervalNotAPoint) {
  // Every trial of both arms at the limit: no search time is known. The RMST's interval is the
  // exact binomial bound, tau x 0.025^(1/n); the difference's is not [0, 0].
  const Arm a = arm({1200, 1200, 1200, 1200, 1200, 1200, 1200, 1200}, 1200);
  const Rmst r = restricted_mean(kaplan_meier(a.time, a.finished), 1200);
  EXPECT_TRUE(r.no_events);
  EXPECT_DOUBLE_EQ(r.mean, 1200);
  EXPECT_NEAR(r.ci_low, 1200 * std::pow(0.025, 1.0 / 8), 1e-9);
  EXPECT_DOUBLE_EQ(r.ci_high, 1200);
  const PairedRmst d = paired_rmst(a, a, 1200, {}, "censored");
  EXPECT_TRUE(d.ci_widened);
  EXPECT_NEAR(d.ci_low, r.ci_low - 1200, 1e-9);
  EXPECT_NEAR(d.ci_high, 1200 - r.ci_low, 1e-9);
  EXPECT_DOUBLE_EQ(d.p, 1.0);
  const Equivalence e = tost_paired(d.pair_differences, 180);
  EXPECT_FALSE(e.tested) << "no variance: equivalence cannot be claimed from censored trials";
  EXPECT_DOUBLE_EQ(e.p, 1.0);
}

TEST(Comparison, CensoringBeforeTheHorizonSwapsWholeTrials) {
  Arm a = arm({10, 20, 30, 40, 50, 60}, 100);
  Arm b = arm({15, 25, 35, 45, 55, 65}, 100);
  b.finished[2] = false;  // censored at 35 s, before tau
  const PairedRmst r = paired_rmst(a, b, 100, {}, "early");
  EXPECT_FALSE(r.censoring_at_horizon);
  EXPECT_FALSE(r.exact);
  EXPECT_GT(r.p, 0.0);
  EXPECT_LE(r.p, 1.0);
  EXPECT_EQ(r.p, paired_rmst(a, b, 100, {}, "early").p) << "seeded";
}

TEST(Comparison, TostNeedsTheIntervalInsideTheMargin) {
  const std::vector<double> d = {1, 2, 3, 4, 5};  // mean 3, se 0.7071
  const Equivalence wide = tost_paired(d, 10);
  ASSERT_TRUE(wide.tested);
  EXPECT_NEAR(wide.t_lower, 13 / std::sqrt(2.5 / 5), 1e-12);
  EXPECT_NEAR(wide.t_upper, -7 / std::sqrt(2.5 / 5), 1e-12);
  EXPECT_NEAR(wide.p, student_t_cdf(wide.t_upper, 4), 1e-15);
  EXPECT_LT(wide.p, 0.001);
  EXPECT_GT(tost_paired(d, 1).p, 0.5) << "a margin below the mean difference is never met";
  EXPECT_FALSE(tost_paired(d, 0).tested) << "no margin declared";
}

TEST(Comparison, VerdictsComeFromOneVocabulary) {
  EXPECT_EQ(verdict("FL", 0.0031, true, 0.9, 35, 0.05), "FL faster (Holm p = 0.003)");
  EXPECT_EQ(verdict("FL", 0.2, true, 0.01, 35.4, 0.05), "equivalent within +/- 35 s");
  EXPECT_EQ(verdict("FL", 0.2, false, 0.01, 35, 0.05), "inconclusive") << "untested equivalence";
  EXPECT_EQ(verdict("L", 0.2, true, 0.2, 35, 0.05), "inconclusive");
  EXPECT_EQ(verdict("L", 0.0004, true, 0.2, 35, 0.05), "L faster (Holm p < 0.001)");
}

}  // namespace
}  // namespace levyswarm::stats
