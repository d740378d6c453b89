#pragma once
// Statistics of an experiment's trials: descriptive statistics with a Student t confidence
// interval, the rank tests that compare strategies, and survival statistics for right-censored
// times (Kaplan-Meier, its median, the restricted mean, the log-rank test) (docs/experiments.md,
// "Statistics"). Pure functions of their inputs; no I/O.

#include <limits>
#include <string>
#include <vector>

namespace levyswarm::stats {

/// Descriptive statistics of one sample.
struct Summary {
  int n = 0;
  double mean = 0;
  double median = 0;
  double sd = 0;        ///< sample standard deviation (n - 1 in the denominator); 0 if n < 2
  double ci_low = 0;    ///< confidence interval of the mean, Student t with n - 1 dof, its
  double ci_high = 0;   ///< low end cut at summarize's `lowest` (equal to the mean when n < 2)
  bool ci_low_cut = false;  ///< the t interval reached below `lowest`: ci_low is `lowest`
  double min = 0;
  double max = 0;
};

/// Summary of values; confidence in (0, 1), e.g. 0.95. `lowest`: the least value the quantity
/// can take (0 for a time or a count); the symmetric t interval's low end is cut there, as a
/// mean of values >= lowest cannot lie below it.
Summary summarize(std::vector<double> values, double confidence = 0.95,
                  double lowest = -std::numeric_limits<double>::infinity());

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

/// Average ranks (1-based) of values; ties share the mean of their ranks. Values within a
/// relative 1e-9 of each other are tied (in the rank tests too, and a paired difference that
/// small is a zero): the same time computed along two floating-point paths differs in its last
/// bits, and p must not depend on that.
std::vector<double> average_ranks(const std::vector<double>& values);

/// Quantile of the standard normal: the z with normal_cdf(z) = p, p in (0, 1).
double normal_quantile(double p);

// Survival statistics of right-censored times. A trial's "event" is that it finished (found
// every target); a censored trial was still searching at its time. S(t) is the fraction of
// trials not yet finished at t. Conventions follow statsmodels.duration.survfunc (0.13), which
// the tests check against (tests/unit/experiment/survival_statsmodels_test.py).

/// One distinct observed time of a Kaplan-Meier estimate.
struct KaplanMeierStep {
  double time = 0;        ///< observed time (the unit of the input, e.g. s)
  int at_risk = 0;        ///< trials with time >= this time (not finished, not censored before)
  int events = 0;         ///< trials that finished at this time
  int censored = 0;       ///< trials censored at this time (they count at risk here)
  double survival = 1;    ///< S just after this time: product over times <= t of 1 - d / n
  double se = 0;          ///< Greenwood standard error of survival; NaN once survival is 0
};

/// Kaplan-Meier estimate of S(t) for one sample.
struct KaplanMeier {
  int n = 0;                            ///< trials
  std::vector<KaplanMeierStep> steps;   ///< every distinct time, ascending (events or censorings)
};

/// Kaplan-Meier estimate of times (finite) with event[i] = trial i finished at times[i]
/// (false: censored, still running at times[i]). Ties: events at t happen before censorings at t.
KaplanMeier kaplan_meier(const std::vector<double>& times, const std::vector<bool>& event);

/// S(t) of a Kaplan-Meier estimate: 1 before the first event, right-continuous steps, and the
/// last value after the last observed time.
double survival_at(const KaplanMeier& km, double t);

/// A Kaplan-Meier quantile with its confidence interval.
struct KmQuantile {
  double value = 0;   ///< smallest event time with S < 1 - p (strict, as SAS and statsmodels;
                      ///< S within 1e-12 relative of 1 - p counts as equal: rounding);
                      ///< +infinity if S never falls below 1 - p (not reached)
  double ci_low = 0;  ///< NaN if no event time passes the test below (undefined)
  double ci_high = 0; ///< +infinity if the last event time passes (not reached); NaN if undefined
};

/// Quantile p (0.5: the median) of the time to the event, with the confidence interval of
/// Brookmeyer & Crowley (1982) on the cloglog scale (statsmodels SurvfuncRight.quantile_ci,
/// method "cloglog"): the event times t_j with |g(S(t_j)) - g(1 - p)| <= z se(g(S(t_j))),
/// g(x) = log(-log x), se by the delta method from Greenwood's; the interval runs from the first
/// such t_j to the event time after the last such t_j.
KmQuantile km_quantile(const KaplanMeier& km, double p = 0.5, double confidence = 0.95);

/// Restricted mean survival time: the mean of min(T, tau), the area under S from 0 to tau.
struct Rmst {
  double tau = 0;      ///< horizon (the unit of the times)
  double mean = 0;     ///< integral of S(t) dt over [0, tau]
  double se = 0;       ///< standard error, Klein & Moeschberger (2003), section 4.5 (Greenwood type)
  double ci_low = 0;   ///< mean - z se, cut at 0 (no_events: tau ((1 - c) / 2)^(1/n at tau))
  double ci_high = 0;  ///< mean + z se, cut at tau (no_events: tau)
  /// No trial finished by tau (e.g. every one censored at the limit): the se is 0 but the
  /// interval is not; it runs from the RMST that the exact binomial bound on S(tau) allows.
  bool no_events = false;
};

/// RMST of a Kaplan-Meier estimate up to tau > 0 (times >= 0; S after the last observed time is
/// taken as its last value). Var = sum over event times t_i <= tau of A_i^2 d_i / (n_i (n_i - d_i)),
/// A_i = integral of S from t_i to tau (a term with d_i = n_i has A_i = 0 and is 0).
Rmst restricted_mean(const KaplanMeier& km, double tau, double confidence = 0.95);

/// Two-sample log-rank test (statsmodels.duration.survfunc.survdiff, weight_type None).
struct LogRank {
  double observed_a = 0;   ///< events in sample a
  double expected_a = 0;   ///< events expected in a under equal hazards (sum of d n_a / n)
  double variance = 0;     ///< variance of observed_a - expected_a (hypergeometric)
  double chi_square = 0;   ///< (O_a - E_a)^2 / variance, 1 dof; 0 if variance is 0
  double p = 1;            ///< upper tail of chi-square with 1 dof; 1 if variance is 0
};

/// Log-rank test of two right-censored samples (times and event flags as kaplan_meier's).
LogRank log_rank(const std::vector<double>& times_a, const std::vector<bool>& event_a,
                 const std::vector<double>& times_b, const std::vector<bool>& event_b);

}  // namespace levyswarm::stats
