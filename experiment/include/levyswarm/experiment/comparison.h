#pragma once
// The comparisons behind the report's verdicts (docs/experiments.md, "Statistics"): the paired
// difference of restricted mean search times with a paired bootstrap CI and a sign-flip
// permutation test, Schuirmann's two one-sided tests (TOST) for equivalence, Holm's correction
// over a family, and the one vocabulary of verdicts. Pure and seeded: the same inputs and seed
// give the same bits.

#include <cstdint>
#include <string>
#include <vector>

namespace levyswarm::stats {

/// Right-censored times of one arm: time[i] (s) with finished[i] (false: still searching then).
struct Arm {
  std::vector<double> time;
  std::vector<bool> finished;
};

/// Monte Carlo and bootstrap settings of a comparison (declared in the experiment file).
struct ResampleSpec {
  int resamples = 10000;      ///< bootstrap resamples, and permutation draws where not exact
  uint64_t seed = 1;          ///< the generator's seed (mixed with the comparison's name)
  double confidence = 0.95;   ///< of the bootstrap interval
  /// Largest number of non-zero pair differences for the exact sign-flip distribution.
  int exact_max_pairs = 22;
};

/// The paired difference of RMSTs (arm a minus arm b, pairs matched by index: the same seed).
struct PairedRmst {
  int pairs = 0;
  double tau = 0;               ///< horizon (s)
  double rmst_a = 0;            ///< Kaplan-Meier RMST of a up to tau (s)
  double rmst_b = 0;
  double difference = 0;        ///< rmst_a - rmst_b (s); negative: a is faster
  double ci_low = 0;            ///< paired bootstrap percentile interval of the difference (s)
  double ci_high = 0;
  /// Every resample gave the same difference (e.g. all pairs censored in both arms): the
  /// interval is widened to [a's RMST low - b's high, a's high - b's low], the arms' own
  /// (honest) intervals, instead of a width of zero.
  bool ci_widened = false;
  int a_faster = 0;             ///< pairs whose min(T, tau) is smaller for a
  int b_faster = 0;
  double p = 1;                 ///< two-sided permutation p: H0 a and b exchangeable in each pair
  bool exact = false;           ///< p from all 2^m sign flips (m non-zero differences)
  /// Every censored time is >= tau, so min(T, tau) is observed for every trial and the
  /// difference equals the mean of the pair differences of min(T, tau).
  bool censoring_at_horizon = false;
  std::vector<double> pair_differences;  ///< min(T_a, tau) - min(T_b, tau) per pair (s)
};

/// Paired RMST comparison. a and b hold the same number of trials, pair i = a[i] with b[i].
/// The bootstrap resamples pairs (each resample's RMSTs from Kaplan-Meier estimates); the
/// permutation test swaps the two trials of a pair (with their censoring flags), exactly when
/// censoring_at_horizon and m <= exact_max_pairs, else by `resamples` random swaps ((k + 1) /
/// (draws + 1)). `name` seeds the comparison's own stream. Throws std::invalid_argument.
PairedRmst paired_rmst(const Arm& a, const Arm& b, double tau, const ResampleSpec& spec,
                       const std::string& name);

/// The unpaired difference of RMSTs of two independent samples, with a bootstrap percentile CI
/// (each arm resampled on its own; widened as paired_rmst's when degenerate).
struct UnpairedRmst {
  double tau = 0;
  double rmst_a = 0;
  double rmst_b = 0;
  double difference = 0;
  double ci_low = 0;
  double ci_high = 0;
  bool ci_widened = false;
};
UnpairedRmst unpaired_rmst(const Arm& a, const Arm& b, double tau, const ResampleSpec& spec,
                           const std::string& name);

/// The paired difference of the means of a measure observed in every trial (finds per hour
/// where targets regrow): paired_rmst with nothing censored and tau beyond every value, so its
/// RMSTs are the arms' means, its interval the paired bootstrap of the mean pair difference and
/// its p the sign-flip permutation's. Throws std::invalid_argument (sizes, a negative or
/// non-finite value).
PairedRmst paired_mean(const std::vector<double>& a, const std::vector<double>& b, const ResampleSpec& spec,
                       const std::string& name);
/// The unpaired difference of means, as unpaired_rmst with nothing censored.
UnpairedRmst unpaired_mean(const std::vector<double>& a, const std::vector<double>& b, const ResampleSpec& spec,
                           const std::string& name);

/// Schuirmann's two one-sided paired t tests of H0: |mean difference| >= margin.
struct Equivalence {
  bool tested = false;      ///< false: not enough information (see why_not); p = 1
  std::string why_not;
  double margin = 0;        ///< the declared margin (s), > 0
  double mean = 0;          ///< mean of the differences (s)
  double se = 0;
  int dof = 0;
  double t_lower = 0;       ///< (mean + margin) / se, tests H0 mean <= -margin
  double t_upper = 0;       ///< (mean - margin) / se, tests H0 mean >= margin
  double p = 1;             ///< max of the two one-sided p (statsmodels ttost_paired)
};
Equivalence tost_paired(const std::vector<double>& differences, double margin);

/// Holm's step-down adjustment, in the order given: adjusted p_(j) = max over i <= j of
/// min(1, (m - i + 1) p_(i)) for the sorted p (statsmodels multipletests "holm").
std::vector<double> holm_adjust(const std::vector<double>& p);

/// The verdict of one comparison from its Holm-adjusted p-values at family-wise level alpha:
/// "<faster> faster (Holm p = P)" (or "Holm p < 0.001") if the difference is significant, else "equivalent within
/// +/- M s" if the equivalence is, else "inconclusive". `faster` names the better arm; `better`
/// and `unit` are the words of another measure (e.g. "finds more", "finds/h").
std::string verdict(const std::string& faster, double holm_p, bool equivalence_tested,
                    double holm_p_equivalence, double margin_s, double alpha,
                    const std::string& better = "faster", const std::string& unit = "s");

/// p as the verdicts and tables print it: 2 significant digits, "<0.001" below 0.001.
std::string p_text(double p);

}  // namespace levyswarm::stats
