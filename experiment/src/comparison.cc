#include "levyswarm/experiment/comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "levyswarm/agents/rng.h"
#include "levyswarm/experiment/stats.h"

namespace levyswarm::stats {

namespace {

void check_arm(const Arm& a, const char* what) {
  if (a.time.empty() || a.time.size() != a.finished.size())
    throw std::invalid_argument(std::string(what) + ": an arm needs times and flags of one length > 0");
}

Rmst arm_rmst(const Arm& a, double tau, double confidence) {
  return restricted_mean(kaplan_meier(a.time, a.finished), tau, confidence);
}

// Whether every censored time is at or beyond tau (within rounding): then min(T, tau) is known.
bool censored_at_horizon(const Arm& a, double tau) {
  for (std::size_t i = 0; i < a.time.size(); ++i)
    if (!a.finished[i] && a.time[i] < tau * (1 - 1e-9)) return false;
  return true;
}

// The percentile interval of sorted draws (linear interpolation, as numpy's default quantile).
std::pair<double, double> percentile_interval(std::vector<double> draws, double confidence) {
  std::sort(draws.begin(), draws.end());
  const auto at = [&](double q) {
    const double pos = q * static_cast<double>(draws.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, draws.size() - 1);
    return draws[lo] + (pos - static_cast<double>(lo)) * (draws[hi] - draws[lo]);
  };
  return {at((1 - confidence) / 2), at((1 + confidence) / 2)};
}

bool degenerate(const std::vector<double>& draws) {
  const auto [lo, hi] = std::minmax_element(draws.begin(), draws.end());
  return *hi - *lo <= 1e-12 * std::max(1.0, std::fabs(*hi));
}

Arm resample(const Arm& a, const std::vector<std::size_t>& idx) {
  Arm r;
  for (std::size_t i : idx) {
    r.time.push_back(a.time[i]);
    r.finished.push_back(a.finished[i]);
  }
  return r;
}

std::vector<std::size_t> draw_indices(Rng& rng, std::size_t n) {
  std::vector<std::size_t> idx(n);
  for (auto& i : idx) i = static_cast<std::size_t>(rng.below(n));
  return idx;
}

// Two-sided sign-flip p of the sum of d: exact over all 2^m flips of the m non-zero values
// (Gray code: one flip per step), else Monte Carlo.
std::pair<double, bool> sign_flip_p(const std::vector<double>& d, const ResampleSpec& spec, Rng& rng) {
  std::vector<double> nz;
  double scale = 0;
  for (double x : d) {
    scale += std::fabs(x);
    if (x != 0.0) nz.push_back(x);
  }
  if (nz.empty()) return {1.0, true};
  const double observed = std::fabs(std::accumulate(nz.begin(), nz.end(), 0.0));
  const double tol = 1e-9 * scale;
  const int m = static_cast<int>(nz.size());
  if (m <= spec.exact_max_pairs) {
    std::vector<int> sign(static_cast<std::size_t>(m), 1);
    double sum = std::accumulate(nz.begin(), nz.end(), 0.0);
    uint64_t count = std::fabs(sum) >= observed - tol ? 1 : 0;
    const uint64_t total = uint64_t{1} << m;
    for (uint64_t k = 1; k < total; ++k) {
      const auto bit = static_cast<std::size_t>(__builtin_ctzll(k));
      sum -= 2.0 * sign[bit] * nz[bit];
      sign[bit] = -sign[bit];
      if (std::fabs(sum) >= observed - tol) ++count;
    }
    return {static_cast<double>(count) / static_cast<double>(total), true};
  }
  uint64_t count = 0;
  for (int r = 0; r < spec.resamples; ++r) {
    double sum = 0;
    for (double x : nz) sum += (rng.next_u64() >> 63) ? -x : x;
    if (std::fabs(sum) >= observed - tol) ++count;
  }
  return {(static_cast<double>(count) + 1.0) / (spec.resamples + 1.0), false};
}

void check_spec(const ResampleSpec& spec, double tau, const char* what) {
  if (!(tau > 0) || !std::isfinite(tau)) throw std::invalid_argument(std::string(what) + ": tau must be > 0");
  if (spec.resamples < 1) throw std::invalid_argument(std::string(what) + ": resamples must be >= 1");
  if (!(spec.confidence > 0 && spec.confidence < 1))
    throw std::invalid_argument(std::string(what) + ": confidence must be in (0, 1)");
}

}  // namespace

PairedRmst paired_rmst(const Arm& a, const Arm& b, double tau, const ResampleSpec& spec,
                       const std::string& name) {
  check_arm(a, "paired_rmst");
  check_arm(b, "paired_rmst");
  check_spec(spec, tau, "paired_rmst");
  if (a.time.size() != b.time.size()) throw std::invalid_argument("paired_rmst: arms of different sizes");
  const std::size_t n = a.time.size();
  PairedRmst r;
  r.pairs = static_cast<int>(n);
  r.tau = tau;
  const Rmst ra = arm_rmst(a, tau, spec.confidence);
  const Rmst rb = arm_rmst(b, tau, spec.confidence);
  r.rmst_a = ra.mean;
  r.rmst_b = rb.mean;
  r.difference = ra.mean - rb.mean;
  r.censoring_at_horizon = censored_at_horizon(a, tau) && censored_at_horizon(b, tau);
  for (std::size_t i = 0; i < n; ++i) {
    const double ta = std::min(a.time[i], tau);
    const double tb = std::min(b.time[i], tau);
    double d = ta - tb;
    if (std::fabs(d) <= 1e-9 * std::max(ta, tb)) d = 0;  // one time along two rounding paths
    r.pair_differences.push_back(d);
    r.a_faster += d < 0;
    r.b_faster += d > 0;
  }

  Rng boot(named_stream_seed(spec.seed, "bootstrap " + name));
  std::vector<double> draws(static_cast<std::size_t>(spec.resamples));
  for (auto& draw : draws) {
    const std::vector<std::size_t> idx = draw_indices(boot, n);
    if (r.censoring_at_horizon) {
      double sum = 0;
      for (std::size_t i : idx) sum += r.pair_differences[i];
      draw = sum / static_cast<double>(n);
    } else {
      draw = arm_rmst(resample(a, idx), tau, spec.confidence).mean -
             arm_rmst(resample(b, idx), tau, spec.confidence).mean;
    }
  }
  if (degenerate(draws)) {
    r.ci_widened = true;
    r.ci_low = ra.ci_low - rb.ci_high;
    r.ci_high = ra.ci_high - rb.ci_low;
  } else {
    std::tie(r.ci_low, r.ci_high) = percentile_interval(std::move(draws), spec.confidence);
  }

  Rng perm(named_stream_seed(spec.seed, "permutation " + name));
  if (r.censoring_at_horizon) {
    std::tie(r.p, r.exact) = sign_flip_p(r.pair_differences, spec, perm);
  } else {
    // Censored before the horizon: swap whole trials (time and flag) and recompute the RMSTs.
    const double observed = std::fabs(r.difference);
    uint64_t count = 0;
    for (int k = 0; k < spec.resamples; ++k) {
      Arm xa = a;
      Arm xb = b;
      for (std::size_t i = 0; i < n; ++i)
        if (perm.next_u64() >> 63) {
          std::swap(xa.time[i], xb.time[i]);
          const bool f = xa.finished[i];
          xa.finished[i] = xb.finished[i];
          xb.finished[i] = f;
        }
      const double d = arm_rmst(xa, tau, spec.confidence).mean - arm_rmst(xb, tau, spec.confidence).mean;
      if (std::fabs(d) >= observed - 1e-9 * tau) ++count;
    }
    r.p = (static_cast<double>(count) + 1.0) / (spec.resamples + 1.0);
    r.exact = false;
  }
  return r;
}

UnpairedRmst unpaired_rmst(const Arm& a, const Arm& b, double tau, const ResampleSpec& spec,
                           const std::string& name) {
  check_arm(a, "unpaired_rmst");
  check_arm(b, "unpaired_rmst");
  check_spec(spec, tau, "unpaired_rmst");
  UnpairedRmst r;
  r.tau = tau;
  const Rmst ra = arm_rmst(a, tau, spec.confidence);
  const Rmst rb = arm_rmst(b, tau, spec.confidence);
  r.rmst_a = ra.mean;
  r.rmst_b = rb.mean;
  r.difference = ra.mean - rb.mean;
  Rng boot(named_stream_seed(spec.seed, "bootstrap " + name));
  std::vector<double> draws(static_cast<std::size_t>(spec.resamples));
  for (auto& draw : draws) {
    const Arm xa = resample(a, draw_indices(boot, a.time.size()));
    const Arm xb = resample(b, draw_indices(boot, b.time.size()));
    draw = arm_rmst(xa, tau, spec.confidence).mean - arm_rmst(xb, tau, spec.confidence).mean;
  }
  if (degenerate(draws)) {
    r.ci_widened = true;
    r.ci_low = ra.ci_low - rb.ci_high;
    r.ci_high = ra.ci_high - rb.ci_low;
  } else {
    std::tie(r.ci_low, r.ci_high) = percentile_interval(std::move(draws), spec.confidence);
  }
  return r;
}

namespace {

// Values observed in every trial as an arm, and a horizon beyond all of them.
Arm observed_arm(const std::vector<double>& v, const char* what) {
  Arm a;
  for (double x : v) {
    if (!(x >= 0) || !std::isfinite(x)) throw std::invalid_argument(std::string(what) + ": values must be finite and >= 0");
    a.time.push_back(x);
    a.finished.push_back(true);
  }
  return a;
}

double beyond(const std::vector<double>& a, const std::vector<double>& b) {
  double top = 0;
  for (double x : a) top = std::max(top, x);
  for (double x : b) top = std::max(top, x);
  return 2 * top + 1;
}

}  // namespace

PairedRmst paired_mean(const std::vector<double>& a, const std::vector<double>& b, const ResampleSpec& spec,
                       const std::string& name) {
  return paired_rmst(observed_arm(a, "paired_mean"), observed_arm(b, "paired_mean"), beyond(a, b), spec, name);
}

UnpairedRmst unpaired_mean(const std::vector<double>& a, const std::vector<double>& b, const ResampleSpec& spec,
                           const std::string& name) {
  return unpaired_rmst(observed_arm(a, "unpaired_mean"), observed_arm(b, "unpaired_mean"), beyond(a, b), spec, name);
}

Equivalence tost_paired(const std::vector<double>& d, double margin) {
  Equivalence e;
  e.margin = margin;
  if (!(margin > 0)) {
    e.why_not = "no equivalence margin declared";
    return e;
  }
  if (d.size() < 2) {
    e.why_not = "fewer than 2 pairs";
    return e;
  }
  const auto n = static_cast<double>(d.size());
  e.mean = std::accumulate(d.begin(), d.end(), 0.0) / n;
  double ss = 0;
  for (double x : d) ss += (x - e.mean) * (x - e.mean);
  const double sd = std::sqrt(ss / (n - 1));
  if (!(sd > 0)) {
    e.why_not = "every pair differs by the same amount: no variance to test with";
    return e;
  }
  e.tested = true;
  e.dof = static_cast<int>(d.size()) - 1;
  e.se = sd / std::sqrt(n);
  e.t_lower = (e.mean + margin) / e.se;
  e.t_upper = (e.mean - margin) / e.se;
  const double p_lower = 1.0 - student_t_cdf(e.t_lower, e.dof);
  const double p_upper = student_t_cdf(e.t_upper, e.dof);
  e.p = std::max(p_lower, p_upper);
  return e;
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isnan(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p[x] < p[y]; });
  std::vector<double> out(p.size(), std::numeric_limits<double>::quiet_NaN());
  const double m = static_cast<double>(order.size());
  double running = 0;
  for (std::size_t j = 0; j < order.size(); ++j) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(j)) * p[order[j]]));
    out[order[j]] = running;
  }
  return out;
}

std::string p_text(double p) {
  if (!std::isfinite(p)) return "-";
  if (p < 0.001) return "<0.001";
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 0.1 ? "%.3f" : "%.2f", p);
  return buf;
}

std::string verdict(const std::string& faster, double holm_p, bool equivalence_tested,
                    double holm_p_equivalence, double margin_s, double alpha, const std::string& better,
                    const std::string& unit) {
  if (holm_p < alpha) {
    const std::string p = p_text(holm_p);
    return faster + " " + better + " (Holm p " + (p[0] == '<' ? p.substr(0, 1) + " " + p.substr(1) : "= " + p) + ")";
  }
  if (equivalence_tested && holm_p_equivalence < alpha) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "equivalent within +/- %.0f ", margin_s);
    return buf + unit;
  }
  return "inconclusive";
}

}  // namespace levyswarm::stats
