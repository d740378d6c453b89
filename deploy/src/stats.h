#pragma once
// Statistics of an experiment's trials: descriptive statistics with a Student t confidence
// interval, and the rank tests that compare strategies (docs/experiments.md, "Statistics").
// Pure functions of their inputs; no I/O.

#include <string>
#include <vector>

namespace levyswarm::stats {

/// Descriptive statistics of one sample.
struct Summary {
  int n = 0;
  double mean = 0;
  double median = 0;
  double sd = 0;        ///< sample standard deviation (n - 1 in the denominator); 0 if n < 2
  double ci_low = 0;    ///< confidence interval of the mean, Student t with n - 1 dof
  double ci_high = 0;   ///< (equal to the mean when n < 2)
  double min = 0;
  double max = 0;
};

/// Summary of values; confidence in (0, 1), e.g. 0.95.
Summary summarize(std::vector<double> values, double confidence = 0.95);

/// Standard normal CDF.
double normal_cdf(double z);

/// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double incomplete_beta(double x, double a, double b);

/// CDF of Student's t with dof > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

/// Quantile of Student's t: the t with student_t_cdf(t, dof) = p, p in (0, 1).
double student_t_quantile(double p, double dof);

/// Result of a two-sided rank test.
struct RankTest {
  std::string test;       ///< "wilcoxon-signed-rank" or "mann-whitney-u"
  int n = 0;              ///< Wilcoxon: non-zero differences used; Mann-Whitney: n1 + n2
  int zeros = 0;          ///< Wilcoxon: zero differences dropped (Wilcoxon's method)
  bool ties = false;      ///< tied ranks were present (average ranks used)
  bool exact = false;     ///< p from the exact permutation distribution, else normal approx.
  double statistic = 0;   ///< Wilcoxon: W+ (sum of ranks of positive a - b); M-W: U of x
  double z = 0;           ///< normal approximation's z (reported even when exact)
  double p = 1;           ///< two-sided p-value
};

/// Largest n (non-zero differences) for the exact Wilcoxon distribution.
inline constexpr int kWilcoxonExactMaxN = 50;
/// Largest n1 + n2 for the exact Mann-Whitney distribution.
inline constexpr int kMannWhitneyExactMaxN = 80;

/// Paired Wilcoxon signed-rank test of a[i] - b[i] (a and b the same length). Zero differences
/// are dropped; ties get average ranks. Exact (the permutation distribution of the signs given
/// the tied ranks) for n <= kWilcoxonExactMaxN, else normal with tie and continuity correction.
RankTest wilcoxon_signed_rank(const std::vector<double>& a, const std::vector<double>& b);

/// Mann-Whitney U test of two independent samples. Ties get average ranks. Exact (the
/// permutation distribution given the tied ranks) for n1 + n2 <= kMannWhitneyExactMaxN, else
/// normal with tie and continuity correction. statistic = U of x = R_x - n_x (n_x + 1) / 2.
RankTest mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y);

/// Average ranks (1-based) of values; ties share the mean of their ranks.
std::vector<double> average_ranks(const std::vector<double>& values);

}  // namespace levyswarm::stats
