#include "levyswarm/experiment/stats.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace levyswarm::stats {

namespace {

// Ties for the rank tests: values within a relative 1e-9 of each other. Two equal search times
// reached along different floating-point paths (step x dt, a difference of two such times)
// differ in their last bits, and an exact comparison would rank them, so that p depended on
// rounding noise (alpha 1.8's L+P vs L: two differences of 46.208 s, 0.33 or 0.35 by the noise).
bool same_value(double x, double y) {
  return std::fabs(x - y) <= 1e-9 * std::max(std::fabs(x), std::fabs(y));
}

// Continued fraction of the incomplete beta function (modified Lentz).
double beta_continued_fraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

// Two-sided p from the lower and upper tail probabilities.
double two_sided(double p_low, double p_high) {
  return std::min(1.0, 2.0 * std::min(p_low, p_high));
}

// Sum over tied groups of t^3 - t, for the variance's tie correction.
double tie_term(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i;
    while (j < values.size() && same_value(values[j], values[i])) ++j;
    const double t = static_cast<double>(j - i);
    sum += t * t * t - t;
    i = j;
  }
  return sum;
}

}  // namespace

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double incomplete_beta(double x, double a, double b) {
  if (!(a > 0 && b > 0) || !(x >= 0 && x <= 1))
    throw std::invalid_argument("incomplete_beta: need a, b > 0 and x in [0, 1]");
  if (x == 0 || x == 1) return x;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                           a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  // The continued fraction converges fast for x < (a + 1) / (a + b + 2); use symmetry otherwise.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(x, a, b) / a;
  return 1.0 - front * beta_continued_fraction(1.0 - x, b, a) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("student_t_cdf: dof must be > 0");
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = 0.5 * incomplete_beta(dof / (dof + t * t), 0.5 * dof, 0.5);
  return t > 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("student_t_quantile: p must be in (0, 1)");
  if (p == 0.5) return 0.0;
  // Bracket, then bisect: the CDF is monotone, and 200 halvings reach double precision.
  double lo = -1.0;
  double hi = 1.0;
  while (student_t_cdf(lo, dof) > p) lo *= 2.0;
  while (student_t_cdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * std::max(1.0, std::fabs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Summary summarize(std::vector<double> v, double confidence, double lowest) {
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("summarize: confidence must be in (0, 1)");
  Summary s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t n = v.size();
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  s.ci_low = s.ci_high = s.mean;
  if (n < 2) return s;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(n - 1));
  const double t = student_t_quantile(0.5 + confidence / 2.0, static_cast<double>(n - 1));
  const double half = t * s.sd / std::sqrt(static_cast<double>(n));
  s.ci_low = s.mean - half;
  s.ci_high = s.mean + half;
  if (s.ci_low < lowest) {
    s.ci_low = lowest;
    s.ci_low_cut = true;
  }
  return s;
}

std::vector<double> average_ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && same_value(values[order[j]], values[order[i]])) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = rank;
    i = j;
  }
  return ranks;
}

RankTest wilcoxon_signed_rank(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("wilcoxon_signed_rank: samples of different lengths");
  RankTest r;
  r.test = "wilcoxon-signed-rank";
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double diff = a[i] - b[i];
    if (same_value(a[i], b[i])) {
      ++r.zeros;
    } else {
      d.push_back(diff);
    }
  }
  const int n = static_cast<int>(d.size());
  r.n = n;
  if (n == 0) return r;  // no evidence either way: p = 1
  std::vector<double> abs_d(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) abs_d[i] = std::fabs(d[i]);
  const std::vector<double> ranks = average_ranks(abs_d);
  const double ties = tie_term(abs_d);
  r.ties = ties > 0;
  double w_plus = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) w_plus += ranks[i];
  r.statistic = w_plus;

  const double nn = n;
  const double mean = nn * (nn + 1) / 4.0;
  const double var = nn * (nn + 1) * (2 * nn + 1) / 24.0 - ties / 48.0;
  const double dev = std::max(0.0, std::fabs(w_plus - mean) - 0.5);
  r.z = var > 0 ? std::copysign(dev / std::sqrt(var), w_plus - mean) : 0.0;

  if (n <= kWilcoxonExactMaxN) {
    // Doubled ranks are integers (average ranks are k or k + 1/2); count the 2^n sign patterns
    // by the sum of the doubled ranks that get a plus sign.
    std::vector<int> r2(ranks.size());
    int total = 0;
    for (std::size_t i = 0; i < ranks.size(); ++i) {
      r2[i] = static_cast<int>(std::lround(2.0 * ranks[i]));
      total += r2[i];
    }
    std::vector<double> count(static_cast<std::size_t>(total) + 1, 0.0);
    count[0] = 1.0;
    int reach = 0;
    for (int w : r2) {
      for (int s = reach; s >= 0; --s)
        if (count[s] != 0) count[s + w] += count[s];
      reach += w;
    }
    const double all = std::ldexp(1.0, n);
    const int w2 = static_cast<int>(std::lround(2.0 * w_plus));
    double low = 0;
    double high = 0;
    for (int s = 0; s <= total; ++s) {
      if (s <= w2) low += count[s];
      if (s >= w2) high += count[s];
    }
    r.exact = true;
    r.p = two_sided(low / all, high / all);
  } else {
    r.p = var > 0 ? std::min(1.0, 2.0 * (1.0 - normal_cdf(std::fabs(r.z)))) : 1.0;
  }
  return r;
}

RankTest mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y) {
  RankTest r;
  r.test = "mann-whitney-u";
  const int n1 = static_cast<int>(x.size());
  const int n2 = static_cast<int>(y.size());
  r.n = n1 + n2;
  if (n1 == 0 || n2 == 0) return r;
  std::vector<double> all(x);
  all.insert(all.end(), y.begin(), y.end());
  const std::vector<double> ranks = average_ranks(all);
  const double ties = tie_term(all);
  r.ties = ties > 0;
  double rx = 0;
  for (int i = 0; i < n1; ++i) rx += ranks[i];
  const double u = rx - n1 * (n1 + 1.0) / 2.0;
  r.statistic = u;

  const double nn = n1 + n2;
  const double mean = n1 * static_cast<double>(n2) / 2.0;
  const double var = n1 * static_cast<double>(n2) / 12.0 * ((nn + 1) - ties / (nn * (nn - 1)));
  const double dev = std::max(0.0, std::fabs(u - mean) - 0.5);
  r.z = var > 0 ? std::copysign(dev / std::sqrt(var), u - mean) : 0.0;

  if (n1 + n2 <= kMannWhitneyExactMaxN) {
    // Distribution of the doubled rank sum of a random k-subset, k = n1, over all C(N, k).
    const int k = n1;
    std::vector<int> r2(ranks.size());
    int total = 0;
    for (std::size_t i = 0; i < ranks.size(); ++i) {
      r2[i] = static_cast<int>(std::lround(2.0 * ranks[i]));
      total += r2[i];
    }
    const std::size_t width = static_cast<std::size_t>(total) + 1;
    std::vector<double> count(static_cast<std::size_t>(k + 1) * width, 0.0);
    auto at = [&](int j, int s) -> double& { return count[static_cast<std::size_t>(j) * width + s]; };
    at(0, 0) = 1.0;
    int reach = 0;
    for (int w : r2) {
      for (int j = k - 1; j >= 0; --j)
        for (int s = reach; s >= 0; --s)
          if (at(j, s) != 0) at(j + 1, s + w) += at(j, s);
      reach += w;
    }
    const int rx2 = static_cast<int>(std::lround(2.0 * rx));
    double low = 0;
    double high = 0;
    double sum = 0;
    for (int s = 0; s <= total; ++s) {
      const double c = at(k, s);
      sum += c;
      if (s <= rx2) low += c;
      if (s >= rx2) high += c;
    }
    r.exact = true;
    r.p = two_sided(low / sum, high / sum);
  } else {
    r.p = var > 0 ? std::min(1.0, 2.0 * (1.0 - normal_cdf(std::fabs(r.z)))) : 1.0;
  }
  return r;
}

double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("normal_quantile: p must be in (0, 1)");
  // Bisection on the monotone CDF, as student_t_quantile.
  double lo = -40.0;
  double hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::fabs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (normal_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

void check_censored_sample(const std::vector<double>& times, const std::vector<bool>& event,
                           const char* who) {
  if (times.size() != event.size())
    throw std::invalid_argument(std::string(who) + ": times and event flags of different lengths");
  for (double t : times)
    if (!std::isfinite(t)) throw std::invalid_argument(std::string(who) + ": a time is not finite");
}

// Distinct times ascending with, per time, (events, all observations).
std::vector<std::pair<double, std::pair<int, int>>> count_by_time(const std::vector<double>& times,
                                                                  const std::vector<bool>& event) {
  std::map<double, std::pair<int, int>> by_time;
  for (std::size_t i = 0; i < times.size(); ++i) {
    auto& c = by_time[times[i]];
    c.first += event[i] ? 1 : 0;
    c.second += 1;
  }
  return {by_time.begin(), by_time.end()};
}

}  // namespace

KaplanMeier kaplan_meier(const std::vector<double>& times, const std::vector<bool>& event) {
  check_censored_sample(times, event, "kaplan_meier");
  KaplanMeier km;
  km.n = static_cast<int>(times.size());
  int at_risk = km.n;
  double s = 1.0;
  double greenwood = 0;  // sum of d / (n (n - d)) over event times so far
  for (const auto& [t, c] : count_by_time(times, event)) {
    KaplanMeierStep step;
    step.time = t;
    step.at_risk = at_risk;
    step.events = c.first;
    step.censored = c.second - c.first;
    if (step.events > 0) {
      const double n = at_risk;
      const double d = step.events;
      s *= 1.0 - d / n;
      greenwood = step.events == at_risk ? std::nan("") : greenwood + d / (n * (n - d));
    }
    step.survival = s;
    step.se = s > 0 ? s * std::sqrt(greenwood) : std::nan("");
    km.steps.push_back(step);
    at_risk -= c.second;
  }
  return km;
}

double survival_at(const KaplanMeier& km, double t) {
  double s = 1.0;
  for (const auto& step : km.steps) {
    if (step.time > t) break;
    s = step.survival;
  }
  return s;
}

KmQuantile km_quantile(const KaplanMeier& km, double p, double confidence) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("km_quantile: p must be in (0, 1)");
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("km_quantile: confidence must be in (0, 1)");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double z = normal_quantile(0.5 + confidence / 2.0);
  const double target = std::log(-std::log(1.0 - p));
  std::vector<const KaplanMeierStep*> ev;
  for (const auto& step : km.steps)
    if (step.events > 0) ev.push_back(&step);
  KmQuantile q;
  q.value = kInf;
  // S is a product of rounded factors: an S that is exactly 1 - p (e.g. 20 of 40 finished) may
  // come out an ulp below it. The slack keeps such an S at 1 - p, as exact arithmetic has it.
  constexpr double kRoundingSlack = 1e-12;
  for (const auto* step : ev)
    if (step->survival < (1.0 - p) * (1.0 - kRoundingSlack)) {
      q.value = step->time;
      break;
    }
  // Event times inside the interval: |log(-log S) - log(-log(1 - p))| <= z se, where the delta
  // method gives se(log(-log S)) = se(S) / |S log S|. S = 0 or 1 has no such se and is never in.
  int first = -1;
  int last = -1;
  for (std::size_t j = 0; j < ev.size(); ++j) {
    const double s = ev[j]->survival;
    if (!(s > 0 && s < 1) || !(ev[j]->se > 0)) continue;
    const double r = (std::log(-std::log(s)) - target) * std::fabs(s * std::log(s)) / ev[j]->se;
    if (std::fabs(r) <= z) {
      if (first < 0) first = static_cast<int>(j);
      last = static_cast<int>(j);
    }
  }
  if (first < 0) {
    q.ci_low = q.ci_high = std::nan("");
    return q;
  }
  q.ci_low = ev[first]->time;
  q.ci_high = last + 1 < static_cast<int>(ev.size()) ? ev[last + 1]->time : kInf;
  return q;
}

Rmst restricted_mean(const KaplanMeier& km, double tau, double confidence) {
  if (!(tau > 0) || !std::isfinite(tau))
    throw std::invalid_argument("restricted_mean: tau must be finite and > 0");
  if (!(confidence > 0 && confidence < 1))
    throw std::invalid_argument("restricted_mean: confidence must be in (0, 1)");
  if (!km.steps.empty() && km.steps.front().time < 0)
    throw std::invalid_argument("restricted_mean: times must be >= 0");
  // The event times up to tau; S is constant between them.
  std::vector<const KaplanMeierStep*> ev;
  for (const auto& step : km.steps)
    if (step.events > 0 && step.time <= tau) ev.push_back(&step);
  Rmst r;
  r.tau = tau;
  // area[j] = integral of S from event time j to tau; walked backwards.
  std::vector<double> area(ev.size() + 1, 0.0);
  for (std::size_t j = ev.size(); j-- > 0;) {
    const double next = j + 1 < ev.size() ? ev[j + 1]->time : tau;
    area[j] = area[j + 1] + ev[j]->survival * (next - ev[j]->time);
  }
  r.mean = (ev.empty() ? tau : ev.front()->time) + (ev.empty() ? 0.0 : area[0]);
  double var = 0;
  for (std::size_t j = 0; j < ev.size(); ++j) {
    const double n = ev[j]->at_risk;
    const double d = ev[j]->events;
    if (n > d) var += area[j] * area[j] * d / (n * (n - d));
  }
  r.se = std::sqrt(var);
  const double z = normal_quantile(0.5 + confidence / 2.0);
  r.ci_low = std::max(0.0, r.mean - z * r.se);
  r.ci_high = std::min(tau, r.mean + z * r.se);
  if (ev.empty()) {
    // No finish by tau: Greenwood's variance is 0, yet the n trials still searching at tau only
    // bound S(tau) from below (Clopper-Pearson with 0 events: ((1 - c) / 2)^(1/n)), and S >= S(tau)
    // on [0, tau] because S falls: RMST >= tau S(tau).
    int at_tau = 0;
    for (const auto& step : km.steps)
      if (step.time >= tau) at_tau += step.events + step.censored;
    r.no_events = true;
    r.ci_low = at_tau > 0 ? tau * std::pow((1 - confidence) / 2, 1.0 / at_tau) : 0.0;
    r.ci_high = tau;
  }
  return r;
}

LogRank log_rank(const std::vector<double>& times_a, const std::vector<bool>& event_a,
                 const std::vector<double>& times_b, const std::vector<bool>& event_b) {
  check_censored_sample(times_a, event_a, "log_rank");
  check_censored_sample(times_b, event_b, "log_rank");
  const auto ca = count_by_time(times_a, event_a);
  const auto cb = count_by_time(times_b, event_b);
  LogRank lr;
  int risk_a = static_cast<int>(times_a.size());
  int risk_b = static_cast<int>(times_b.size());
  // Merge the two sorted lists of distinct times.
  std::size_t i = 0;
  std::size_t k = 0;
  while (i < ca.size() || k < cb.size()) {
    const double t = k >= cb.size() || (i < ca.size() && ca[i].first <= cb[k].first) ? ca[i].first
                                                                                      : cb[k].first;
    int d_a = 0;
    int all_a = 0;
    int d_b = 0;
    int all_b = 0;
    if (i < ca.size() && ca[i].first == t) {
      d_a = ca[i].second.first;
      all_a = ca[i].second.second;
      ++i;
    }
    if (k < cb.size() && cb[k].first == t) {
      d_b = cb[k].second.first;
      all_b = cb[k].second.second;
      ++k;
    }
    const double n = risk_a + risk_b;
    const double d = d_a + d_b;
    lr.observed_a += d_a;
    // Times with a single trial at risk carry no information (statsmodels skips them too).
    if (n > 1 && d > 0) {
      const double share = risk_a / n;
      lr.expected_a += d * share;
      lr.variance += share * (1.0 - share) * d * (n - d) / (n - 1.0);
    } else if (d > 0) {
      lr.expected_a += d_a;  // one at risk: observed = expected, no variance
    }
    risk_a -= all_a;
    risk_b -= all_b;
  }
  if (lr.variance > 0) {
    const double diff = lr.observed_a - lr.expected_a;
    lr.chi_square = diff * diff / lr.variance;
    lr.p = std::erfc(std::sqrt(lr.chi_square / 2.0));  // P(chi2_1 > x) = P(|Z| > sqrt(x))
  }
  return lr;
}

}  // namespace levyswarm::stats
