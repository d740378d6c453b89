#include "stats.h"

#include <vector>

#include <gtest/gtest.h>

namespace levyswarm::stats {
namespace {

TEST(StudentT, QuantilesMatchTheTables) {
  // Two-sided 95% critical values (any t table; scipy.stats.t.ppf(0.975, dof)).
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.70620474, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 5), 2.57058184, 1e-7);
  EXPECT_NEAR(student_t_quantile(0.975, 19), 2.09302405, 1e-7);
  EXPECT_NEAR(student_t_quantile(0.975, 1000), 1.96233908, 1e-7);
  EXPECT_NEAR(student_t_quantile(0.025, 19), -2.09302405, 1e-7);
  EXPECT_NEAR(student_t_cdf(1.5, 3.5), 0.8910909064923275, 1e-9);
  EXPECT_DOUBLE_EQ(student_t_cdf(0.0, 7), 0.5);
}

TEST(Summarize, KnownSample) {
  // mean 5, sd 2.13809; 95% CI 5 -+ 2.36462 x 2.13809 / sqrt(8).
  const Summary s = summarize({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_NEAR(s.sd, 2.138089935299395, 1e-12);
  EXPECT_NEAR(s.ci_low, 3.2125120822041073, 1e-9);
  EXPECT_NEAR(s.ci_high, 6.787487917795893, 1e-9);
  EXPECT_EQ(s.min, 2);
  EXPECT_EQ(s.max, 9);
  const Summary one = summarize({3.0});
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.ci_low, 3.0);
}

TEST(AverageRanks, TiesShareTheirMeanRank) {
  EXPECT_EQ(average_ranks({10, 20, 20, 5}), (std::vector<double>{2, 3.5, 3.5, 1}));
}

TEST(Wilcoxon, HollanderWolfeDepressionExample) {
  // Hollander & Wolfe (1973), p. 29: Hamilton depression scale before (x) and after (y) a
  // tranquilizer; the textbook's (and R's wilcox.test) V = 40, one-sided p = 0.01953, so the
  // two-sided p is 0.0390625 (exact).
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const RankTest t = wilcoxon_signed_rank(x, y);
  EXPECT_EQ(t.n, 9);
  EXPECT_DOUBLE_EQ(t.statistic, 40.0);
  EXPECT_TRUE(t.exact);
  EXPECT_NEAR(t.p, 0.0390625, 1e-12);
  // Swapping the samples mirrors the statistic, not the p-value.
  const RankTest s = wilcoxon_signed_rank(y, x);
  EXPECT_DOUBLE_EQ(s.statistic, 5.0);
  EXPECT_NEAR(s.p, t.p, 1e-12);
}

TEST(Wilcoxon, ZerosAreDroppedAndAllEqualGivesOne) {
  const RankTest t = wilcoxon_signed_rank({1, 2, 3, 4}, {1, 2, 3, 4});
  EXPECT_EQ(t.n, 0);
  EXPECT_EQ(t.zeros, 4);
  EXPECT_EQ(t.p, 1.0);
  // Censored pairs (both at the limit) are zeros: 5 wins of 5 remain, p = 2 / 2^5.
  const RankTest c = wilcoxon_signed_rank({1, 2, 3, 4, 5, 60, 60}, {2, 4, 6, 8, 10, 60, 60});
  EXPECT_EQ(c.n, 5);
  EXPECT_EQ(c.zeros, 2);
  EXPECT_NEAR(c.p, 2.0 / 32.0, 1e-12);
}

TEST(Wilcoxon, NormalApproximationWithTiesMatchesScipy) {
  // 60 pairs with many ties and two zeros (> kWilcoxonExactMaxN non-zero differences):
  // scipy.stats.wilcoxon(p, q, method='approx', correction=True) gives p = 0.10725344635829206.
  const std::vector<double> p = {2.0, -2.6, 0.4, -0.6, -0.5, -0.2, -2.0, -0.2, -0.9, 3.3, 0.2, -0.4, -0.3, -0.7, -1.1, -0.4, 0.5, -0.2, 1.0, -0.2, 0.0, 1.5, 0.5, -0.5, -0.2, 0.5, 1.9, -0.3, -0.2, 1.0, -0.9, -0.3, 0.9, 0.6, 0.1, 0.7, -2.8, 1.0, -1.0, -1.7, 0.3, 0.7, -0.4, -1.1, 0.0, -0.1, 1.4, 0.7, 0.2, 1.1, -0.2, -0.9, 0.6, 0.6, -0.2, -0.8, 0.2, -2.5, 0.7, 0.5};
  const std::vector<double> q = {-1.2, 0.5, -0.6, 1.2, -1.6, -0.5, 1.1, 1.6, -1.8, -0.1, 0.7, -0.2, 2.0, -0.8, 0.8, -0.6, 1.8, 0.4, 0.0, -1.3, 2.1, 1.2, 1.2, 1.5, 0.7, -0.2, -0.4, -0.4, 1.8, -1.1, -0.2, 0.1, 0.6, 1.0, -0.8, -1.3, 0.4, 1.6, 1.2, 0.6, 0.1, 0.7, 0.2, 1.2, -0.4, 0.5, 0.3, 0.9, 0.6, 3.0, 1.9, 1.9, -1.6, 0.1, -0.2, 0.9, -1.9, 1.6, 1.5, -0.9};
  const RankTest t = wilcoxon_signed_rank(p, q);
  EXPECT_FALSE(t.exact);
  EXPECT_TRUE(t.ties);
  EXPECT_GT(t.n, kWilcoxonExactMaxN);
  EXPECT_NEAR(t.p, 0.10725344635829206, 1e-9);
}

TEST(MannWhitney, HollanderWolfePermeabilityExample) {
  // Hollander & Wolfe (1973), p. 69 (R's wilcox.test example): W = U = 35, one-sided
  // p = 0.1272, two-sided 0.2544122544 (exact, no ties).
  const std::vector<double> x = {0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
  const std::vector<double> y = {1.15, 0.88, 0.90, 0.74, 1.21};
  const RankTest t = mann_whitney_u(x, y);
  EXPECT_DOUBLE_EQ(t.statistic, 35.0);
  EXPECT_TRUE(t.exact);
  EXPECT_NEAR(t.p, 0.2544122544122544, 1e-12);
  EXPECT_DOUBLE_EQ(mann_whitney_u(y, x).statistic, 15.0);  // U_x + U_y = n1 n2
}

TEST(MannWhitney, NormalApproximationWithTiesMatchesScipy) {
  // scipy.stats.mannwhitneyu(u, w, method='asymptotic', use_continuity=True): U = 674.5,
  // p = 0.0007882190562165806.
  const std::vector<double> u = {-1.0, -0.8, 0.0, 0.6, 2.0, -0.2, 0.8, 0.2, 1.8, 0.7, 1.4, -1.1, -0.2, -0.8, 1.5, 0.7, -0.3, -0.5, 0.5, -0.7, -0.9, 0.5, 2.5, -0.2, -0.6, -1.2, -1.3, 0.5, 0.9, 0.0, 0.3, 0.1, 0.1, -1.5, -0.5, 0.1, -0.8, -0.5, -0.8, -0.3, 0.9, -0.4, -0.2, 0.8, 0.6, 1.7, -2.1, 0.9, -0.5, 0.1};
  const std::vector<double> w = {1.3, 1.6, 1.5, 0.7, 2.1, 0.2, 0.4, 1.3, -0.1, 2.7, 1.5, 2.7, 0.5, 0.1, 0.7, 1.2, -0.1, 0.9, 0.5, 2.1, -0.2, 1.5, -0.1, -0.5, -0.2, -0.7, 0.6, 1.5, 0.7, 1.1, 2.1, 0.8, 0.7, 0.2, -1.1, 1.3, -1.3, 1.2, 0.5, 1.6, 0.4, -0.3, 0.9, -0.1, 0.3};
  const RankTest t = mann_whitney_u(u, w);
  EXPECT_FALSE(t.exact);
  EXPECT_DOUBLE_EQ(t.statistic, 674.5);
  EXPECT_NEAR(t.p, 0.0007882190562165806, 1e-10);
}

TEST(MannWhitney, ExactWithTiesIsAPermutationProbability) {
  // Every value tied: every arrangement has the same rank sum, p = 1.
  EXPECT_DOUBLE_EQ(mann_whitney_u({5, 5, 5}, {5, 5}).p, 1.0);
  // Complete separation of 3 and 3: 2 of C(6,3) = 20 arrangements are as extreme.
  EXPECT_NEAR(mann_whitney_u({1, 2, 3}, {4, 5, 6}).p, 0.1, 1e-12);
}

}  // namespace
}  // namespace levyswarm::stats
