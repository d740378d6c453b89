#include "levyswarm/experiment/stats.h"

#include <cmath>
#include <limits>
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

TEST(Summarize, TheLowEndIsCutWhereTheQuantityCannotGoLower) {
  // Skewed times: mean 34, sd 59.83; the t interval's low end 34 - 2.776 x 59.83 / sqrt(5) < 0.
  const std::vector<double> times = {1, 2, 3, 4, 160};
  const Summary raw = summarize(times);
  EXPECT_LT(raw.ci_low, 0);
  EXPECT_FALSE(raw.ci_low_cut);
  const Summary cut = summarize(times, 0.95, 0.0);
  EXPECT_EQ(cut.ci_low, 0.0);
  EXPECT_TRUE(cut.ci_low_cut);
  EXPECT_EQ(cut.ci_high, raw.ci_high) << "only the low end is cut";
  EXPECT_EQ(cut.mean, raw.mean);
  // Above the floor: unchanged.
  const Summary known = summarize({2, 4, 4, 4, 5, 5, 7, 9}, 0.95, 0.0);
  EXPECT_NEAR(known.ci_low, 3.2125120822041073, 1e-9);
  EXPECT_FALSE(known.ci_low_cut);
}

TEST(AverageRanks, TiesShareTheirMeanRank) {
  EXPECT_EQ(average_ranks({10, 20, 20, 5}), (std::vector<double>{2, 3.5, 3.5, 1}));
}

// Times on the step grid computed along two float paths: the same 46.208 s difference as
// 46.20799999999997 and 46.20800000000001. They are one value, not two ranks.
TEST(AverageRanks, FloatNoiseIsATie) {
  EXPECT_EQ(average_ranks({46.20800000000001, 46.20799999999997, 5}), (std::vector<double>{2.5, 2.5, 1}));
  EXPECT_EQ(average_ranks({46.208, 46.209, 5}), (std::vector<double>{2, 3, 1}));  // a real difference
}

TEST(Wilcoxon, TheSameDifferenceAlongTwoFloatPathsIsATie) {
  // Pairs (a, b) with |a - b| = 46.208 s in the last-bit noise of one another, of opposite signs:
  // tied, their ranks are 2.5 and 2.5, so W+ is the same whichever noise came out larger.
  const double t1 = 601.824, t2 = 555.616;      // 601.824 - 555.616 = 46.208 (plus noise)
  const double u1 = 100.0, u2 = 100.0 + 46.208;  // -46.208 (other noise)
  const RankTest a = wilcoxon_signed_rank({t1, u1, 7, 9}, {t2, u2, 8, 9.0000000000001});
  const RankTest b = wilcoxon_signed_rank({t1, u1 + 1e-12, 7, 9}, {t2, u2, 8, 9});
  EXPECT_EQ(a.zeros, 1);  // 9 vs 9.0000000000001: the same time
  EXPECT_EQ(a.statistic, b.statistic);
  EXPECT_EQ(a.p, b.p);
  EXPECT_TRUE(a.ties);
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
  // scipy.stats.wilcoxon(np.round(p - q, 9), method='approx', correction=True) gives
  // p = 0.10636452026660437 (scipy 1.10). On p - q unrounded it gives 0.10725344635829206: it
  // compares the differences exactly, so 0.4 - (-0.6) and 1.0 - 0.0 are two ranks there.
  const std::vector<double> p = {2.0, -2.6, 0.4, -0.6, -0.5, -0.2, -2.0, -0.2, -0.9, 3.3, 0.2, -0.4, -0.3, -0.7, -1.1, -0.4, 0.5, -0.2, 1.0, -0.2, 0.0, 1.5, 0.5, -0.5, -0.2, 0.5, 1.9, -0.3, -0.2, 1.0, -0.9, -0.3, 0.9, 0.6, 0.1, 0.7, -2.8, 1.0, -1.0, -1.7, 0.3, 0.7, -0.4, -1.1, 0.0, -0.1, 1.4, 0.7, 0.2, 1.1, -0.2, -0.9, 0.6, 0.6, -0.2, -0.8, 0.2, -2.5, 0.7, 0.5};
  const std::vector<double> q = {-1.2, 0.5, -0.6, 1.2, -1.6, -0.5, 1.1, 1.6, -1.8, -0.1, 0.7, -0.2, 2.0, -0.8, 0.8, -0.6, 1.8, 0.4, 0.0, -1.3, 2.1, 1.2, 1.2, 1.5, 0.7, -0.2, -0.4, -0.4, 1.8, -1.1, -0.2, 0.1, 0.6, 1.0, -0.8, -1.3, 0.4, 1.6, 1.2, 0.6, 0.1, 0.7, 0.2, 1.2, -0.4, 0.5, 0.3, 0.9, 0.6, 3.0, 1.9, 1.9, -1.6, 0.1, -0.2, 0.9, -1.9, 1.6, 1.5, -0.9};
  const RankTest t = wilcoxon_signed_rank(p, q);
  EXPECT_FALSE(t.exact);
  EXPECT_TRUE(t.ties);
  EXPECT_GT(t.n, kWilcoxonExactMaxN);
  EXPECT_NEAR(t.p, 0.10636452026660437, 1e-9);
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

TEST(NormalQuantile, InvertsTheCdf) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);  // scipy.stats.norm.ppf
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normal_cdf(normal_quantile(0.01)), 0.01, 1e-14);
}

// Five trials: finished at 1, 2, 2 and 4; one censored at 3.
const std::vector<double> kTimes = {1, 2, 2, 3, 4};
const std::vector<bool> kFinished = {true, true, true, false, true};

TEST(KaplanMeier, HandComputedSteps) {
  const KaplanMeier km = kaplan_meier(kTimes, kFinished);
  ASSERT_EQ(km.n, 5);
  ASSERT_EQ(km.steps.size(), 4u);
  // t = 1: 1 of 5 finish, S = 4/5; t = 2: 2 of 4, S = 0.4; t = 3: a censoring, S stays;
  // t = 4: the last one, S = 0.
  EXPECT_EQ(km.steps[0].at_risk, 5);
  EXPECT_DOUBLE_EQ(km.steps[0].survival, 0.8);
  EXPECT_EQ(km.steps[1].events, 2);
  EXPECT_EQ(km.steps[1].at_risk, 4);
  EXPECT_DOUBLE_EQ(km.steps[1].survival, 0.4);
  EXPECT_EQ(km.steps[2].censored, 1);
  EXPECT_EQ(km.steps[2].events, 0);
  EXPECT_DOUBLE_EQ(km.steps[2].survival, 0.4);
  EXPECT_EQ(km.steps[3].at_risk, 1);
  EXPECT_DOUBLE_EQ(km.steps[3].survival, 0.0);
  // Greenwood: se = S sqrt(sum d / (n (n - d))): 0.8 sqrt(1/20), 0.4 sqrt(1/20 + 2/8).
  EXPECT_NEAR(km.steps[0].se, 0.8 * std::sqrt(0.05), 1e-15);
  EXPECT_NEAR(km.steps[1].se, 0.4 * std::sqrt(0.3), 1e-15);
  EXPECT_TRUE(std::isnan(km.steps[3].se)) << "no Greenwood SE once everyone has finished";
  EXPECT_DOUBLE_EQ(survival_at(km, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(survival_at(km, 2.0), 0.4);  // right-continuous
  EXPECT_DOUBLE_EQ(survival_at(km, 3.5), 0.4);
}

TEST(KaplanMeier, BadInputIsRejected) {
  EXPECT_THROW(kaplan_meier({1, 2}, {true}), std::invalid_argument);
  EXPECT_THROW(kaplan_meier({std::nan("")}, {true}), std::invalid_argument);
}

TEST(KmQuantile, MedianIsTheFirstTimeBelowOneHalf) {
  const KmQuantile q = km_quantile(kaplan_meier(kTimes, kFinished));
  EXPECT_EQ(q.value, 2.0);
  // Two of four finished at distinct times: S = 0.5 exactly at t = 2, not below it, so the
  // median is the next event time, 3 (strict, as statsmodels and SAS). With 20 of 40 the
  // rounded product is an ulp under 0.5; it must still count as 0.5.
  EXPECT_EQ(km_quantile(kaplan_meier({1, 2, 3, 4}, {true, true, true, true})).value, 3.0);
  std::vector<double> t;
  for (int i = 1; i <= 40; ++i) t.push_back(i);
  EXPECT_EQ(km_quantile(kaplan_meier(t, std::vector<bool>(40, true))).value, 21.0);
}

TEST(KmQuantile, CloglogIntervalByHand) {
  // Two trials finishing at 1 and 2: S(1) = 0.5 is the median itself (r = 0, inside); S(2) = 0
  // has no SE. The interval runs from 1 to the event time after 1.
  const KmQuantile two = km_quantile(kaplan_meier({1, 2}, {true, true}));
  EXPECT_EQ(two.value, 2.0);
  EXPECT_EQ(two.ci_low, 1.0);
  EXPECT_EQ(two.ci_high, 2.0);
  // 3 of 10 finish (at 1, 2, 3), 7 censored at 10: the median is not reached. r at t = 1:
  // (log(-log 0.9) - log(log 2)) 0.9 |log 0.9| / (0.9 sqrt(1/90)) = -1.88, inside 1.96, and so
  // are t = 2 and 3; the last event time is inside, so the upper limit is not reached either.
  std::vector<double> t = {1, 2, 3};
  std::vector<bool> e = {true, true, true};
  for (int i = 0; i < 7; ++i) {
    t.push_back(10);
    e.push_back(false);
  }
  const KmQuantile open = km_quantile(kaplan_meier(t, e));
  EXPECT_TRUE(std::isinf(open.value));
  EXPECT_EQ(open.ci_low, 1.0);
  EXPECT_TRUE(std::isinf(open.ci_high));
  // Every trial censored: no event time, no interval.
  const KmQuantile none = km_quantile(kaplan_meier({10, 10}, {false, false}));
  EXPECT_TRUE(std::isinf(none.value));
  EXPECT_TRUE(std::isnan(none.ci_low));
  EXPECT_TRUE(std::isnan(none.ci_high));
}

TEST(Rmst, HandComputedAreaAndVariance) {
  // Area under S up to 4: 1 x 1 + 0.8 x 1 + 0.4 x 2 = 2.6. A_i (area from t_i to 4): 1.6 at
  // t = 1, 0.8 at t = 2, 0 at t = 4: var = 1.6^2 x 1/20 + 0.8^2 x 2/8 = 0.288.
  const Rmst r = restricted_mean(kaplan_meier(kTimes, kFinished), 4.0);
  EXPECT_NEAR(r.mean, 2.6, 1e-14);
  EXPECT_NEAR(r.se, std::sqrt(0.288), 1e-14);
  EXPECT_NEAR(r.ci_low, 2.6 - 1.959963984540054 * std::sqrt(0.288), 1e-9);
  EXPECT_NEAR(r.ci_high, std::min(4.0, 2.6 + 1.959963984540054 * std::sqrt(0.288)), 1e-9);
  EXPECT_LE(r.ci_high, 4.0) << "cut at tau";
  // A shorter horizon cuts the area: up to 1.5, 1 + 0.8 x 0.5.
  EXPECT_NEAR(restricted_mean(kaplan_meier(kTimes, kFinished), 1.5).mean, 1.4, 1e-14);
}

TEST(Rmst, CensoredAtTheLimitGivesTheMeanOfTheCappedTimes) {
  // Every censoring at the limit tau: RMST = mean of min(T, tau), here (10 + 20 + 100 + 100)/4.
  const Rmst r = restricted_mean(kaplan_meier({10, 20, 100, 100}, {true, true, false, false}), 100);
  EXPECT_NEAR(r.mean, 57.5, 1e-12);
  // All censored: S = 1 throughout, RMST = tau with no uncertainty.
  const Rmst all = restricted_mean(kaplan_meier({100, 100}, {false, false}), 100);
  EXPECT_DOUBLE_EQ(all.mean, 100);
  EXPECT_DOUBLE_EQ(all.se, 0);
  EXPECT_DOUBLE_EQ(all.ci_high, 100);
  EXPECT_THROW(restricted_mean(kaplan_meier({1}, {true}), 0.0), std::invalid_argument);
}

TEST(LogRank, HandComputedSmallSamples) {
  // a finishes at 1, b at 2. At t = 1 two at risk, one event: E_a = 1/2, V = 1/4; at t = 2 one
  // at risk (no information). chi2 = (1 - 1/2)^2 / (1/4) = 1, p = P(chi2_1 > 1) = 0.3173.
  const LogRank lr = log_rank({1}, {true}, {2}, {true});
  EXPECT_DOUBLE_EQ(lr.observed_a, 1.0);
  EXPECT_DOUBLE_EQ(lr.expected_a, 0.5);
  EXPECT_NEAR(lr.chi_square, 1.0, 1e-14);
  EXPECT_NEAR(lr.p, 0.31731050786291404, 1e-14);
  // Tied finishes: a at 1, 1; b at 1, 2. At t = 1 four at risk, three finish: E_a = 3/2 and
  // the hypergeometric V = (1/2)(1/2) 3 (4 - 3) / (4 - 1) = 1/4; chi2 = (2 - 3/2)^2 / (1/4) = 1
  // (statsmodels' survdiff agrees).
  const LogRank tied = log_rank({1, 1}, {true, true}, {1, 2}, {true, true});
  EXPECT_DOUBLE_EQ(tied.expected_a, 1.5);
  EXPECT_NEAR(tied.variance, 0.25, 1e-15);
  EXPECT_NEAR(tied.chi_square, 1.0, 1e-14);
}

TEST(LogRank, SameSamplesGiveNoEvidenceAndOrderDoesNotMatter) {
  const LogRank same = log_rank(kTimes, kFinished, kTimes, kFinished);
  EXPECT_NEAR(same.chi_square, 0.0, 1e-14);
  EXPECT_NEAR(same.p, 1.0, 1e-14);
  const LogRank ab = log_rank({1, 2, 3}, {true, true, true}, {4, 5, 6, 9}, {true, true, false, false});
  const LogRank ba = log_rank({4, 5, 6, 9}, {true, true, false, false}, {1, 2, 3}, {true, true, true});
  EXPECT_GT(ab.chi_square, 0.0);
  EXPECT_NEAR(ab.chi_square, ba.chi_square, 1e-12);
  EXPECT_NEAR(ab.p, ba.p, 1e-12);
  // Nothing finished anywhere: no information, p = 1.
  EXPECT_EQ(log_rank({9, 9}, {false, false}, {9}, {false}).p, 1.0);
}

}  // namespace
}  // namespace levyswarm::stats
