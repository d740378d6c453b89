#include "levyswarm/agents/step_length.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "levyswarm/agents/rng.h"
#include "stable_cdf.h"

namespace levyswarm::agents {
namespace {

using levyswarm::testing::ks_critical_1pct;
using levyswarm::testing::ks_distance;
using levyswarm::testing::KsBounds;
using levyswarm::testing::stable_cdf;
using levyswarm::testing::stable_cdf_real_axis;
using levyswarm::testing::stable_pdf;
using levyswarm::testing::stable_pdf_real_axis;
using levyswarm::testing::stable_quantile;

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// KS sample size: the 1% critical value is 1.628 / sqrt(20000) = 0.0115.
constexpr std::size_t kKsSamples = 20000;
// The oracle costs ~12 us, so KS tests evaluate it at every 4th order statistic; the
// monotonicity bracket [lower, upper] is then ~2e-4 wide. Passing needs upper < critical,
// "the test has power" needs lower > critical: both are rigorous.
constexpr std::size_t kKsStride = 4;

std::vector<double> sorted_sample(std::size_t n, Rng& rng,
                                  const std::function<double(Rng&)>& draw) {
  std::vector<double> z(n);
  for (double& v : z) v = draw(rng);
  std::sort(z.begin(), z.end());
  return z;
}

std::function<double(double)> stable_law(double alpha, double gamma = 1.0) {
  return [alpha, gamma](double x) { return stable_cdf(x, alpha, gamma); };
}

// Hill estimate of the tail index from the k largest |z|: k / sum ln(|z|_(i) / |z|_(k+1)).
double hill_tail_index(std::vector<double> z, std::size_t k) {
  for (double& v : z) v = std::abs(v);
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end(),
                   std::greater<>());
  const double threshold = z[k];
  double sum = 0.0;
  for (std::size_t i = 0; i < k; ++i) sum += std::log(z[i] / threshold);
  return static_cast<double>(k) / sum;
}

double median_abs(const std::vector<double>& z) {
  std::vector<double> a(z.size());
  std::transform(z.begin(), z.end(), a.begin(), [](double v) { return std::abs(v); });
  const auto mid = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
  std::nth_element(a.begin(), mid, a.end());
  return *mid;
}

std::string alpha_name(const ::testing::TestParamInfo<double>& info) {
  std::string s = "alpha_" + std::to_string(info.param).substr(0, 3);
  std::replace(s.begin(), s.end(), '.', '_');
  return s;
}

// ---- The oracle against closed forms -----------------------------------------------------

TEST(StableCdfOracle, CauchyAtAlphaOne) {
  for (double x = -60.0; x <= 60.0; x += 0.37) {
    EXPECT_NEAR(stable_cdf(x, 1.0), 0.5 + std::atan(x) / kPi, 1e-11) << "x = " << x;
    EXPECT_NEAR(stable_pdf(x, 1.0), 1.0 / (kPi * (1.0 + x * x)), 1e-11) << "x = " << x;
  }
  for (double x : {-7.0, -1.0, 0.01, 0.3, 2.0, 15.0}) {
    EXPECT_NEAR(stable_cdf_real_axis(x, 1.0), 0.5 + std::atan(x) / kPi, 1e-11) << "x = " << x;
    EXPECT_NEAR(stable_pdf_real_axis(x, 1.0), 1.0 / (kPi * (1.0 + x * x)), 1e-11) << "x = " << x;
  }
  // Far tail: 1 - F = atan(1/x) / pi.
  for (double x : {1e3, 1e6, 1e9}) {
    EXPECT_NEAR((1.0 - stable_cdf(x, 1.0)) / (std::atan(1.0 / x) / kPi), 1.0, 1e-5);
  }
}

TEST(StableCdfOracle, GaussianOfVarianceTwoAtAlphaTwo) {
  for (double x = -12.0; x <= 12.0; x += 0.13) {
    // F = Phi(x / sqrt 2) = erfc(-x / 2) / 2; p = exp(-x^2 / 4) / sqrt(4 pi).
    EXPECT_NEAR(stable_cdf(x, 2.0), 0.5 * std::erfc(-x / 2.0), 1e-11) << "x = " << x;
    EXPECT_NEAR(stable_pdf(x, 2.0), std::exp(-x * x / 4.0) / std::sqrt(4.0 * kPi), 1e-11)
        << "x = " << x;
  }
  for (double x : {-3.0, 0.2, 1.0, 4.5}) {
    EXPECT_NEAR(stable_cdf_real_axis(x, 2.0), 0.5 * std::erfc(-x / 2.0), 1e-11);
    EXPECT_NEAR(stable_pdf_real_axis(x, 2.0), std::exp(-x * x / 4.0) / std::sqrt(4.0 * kPi), 1e-11);
  }
}

TEST(StableCdfOracle, DensityAtZero) {
  // p(0) = (1/pi) int exp(-gamma q^alpha) dq = Gamma(1 + 1/alpha) / (pi gamma^(1/alpha));
  // alpha = 0.5: 2 / pi.
  EXPECT_NEAR(stable_pdf(0.0, 0.5), 2.0 / kPi, 1e-11);
  EXPECT_NEAR(stable_pdf_real_axis(0.0, 0.5), 2.0 / kPi, 1e-11);
  // The slope of the CDF agrees (central difference, error ~ p''(0) h^2 / 6 ~ 1e-7).
  const double h = 1e-4;
  EXPECT_NEAR((stable_cdf(h, 0.5) - stable_cdf(-h, 0.5)) / (2.0 * h), 2.0 / kPi, 1e-6);
  EXPECT_NEAR((stable_cdf_real_axis(h, 0.5) - stable_cdf_real_axis(-h, 0.5)) / (2.0 * h), 2.0 / kPi,
              1e-6);
  for (double alpha : {0.3, 0.7, 1.3, 1.7, 1.95}) {
    for (double gamma : {0.4, 1.0, 3.0}) {
      const double expected = std::tgamma(1.0 + 1.0 / alpha) / (kPi * std::pow(gamma, 1.0 / alpha));
      EXPECT_NEAR(stable_pdf(0.0, alpha, gamma) / expected, 1.0, 1e-10)
          << "alpha " << alpha << " gamma " << gamma;
    }
  }
}

TEST(StableCdfOracle, RayQuadratureAgreesWithTheRealAxisIntegralOfEq1) {
  for (double alpha : {0.5, 0.8, 1.2, 1.5, 1.9}) {
    for (double x : {0.01, 0.1, 0.5, 1.0, 2.5, 7.0}) {
      EXPECT_NEAR(stable_cdf(x, alpha), stable_cdf_real_axis(x, alpha), 1e-10)
          << "alpha " << alpha << " x " << x;
      EXPECT_NEAR(stable_pdf(x, alpha), stable_pdf_real_axis(x, alpha), 1e-10)
          << "alpha " << alpha << " x " << x;
    }
  }
  // A small alpha and a non-unit gamma.
  for (double x : {0.05, 0.4, 1.0}) {
    EXPECT_NEAR(stable_cdf(x, 0.3), stable_cdf_real_axis(x, 0.3), 1e-10);
  }
  for (double x : {0.2, 3.0}) {
    EXPECT_NEAR(stable_cdf(x, 1.5, 2.5), stable_cdf_real_axis(x, 1.5, 2.5), 1e-10);
    EXPECT_NEAR(stable_cdf(x, 0.7, 0.3), stable_cdf_real_axis(x, 0.7, 0.3), 1e-10);
  }
}

TEST(StableCdfOracle, FarTailFollowsTheSeriesOfTheCharacteristicFunction) {
  // 1 - F(x) = (1/pi) sum_k (-1)^(k+1) Gamma(k alpha) / k! sin(k pi alpha / 2) x^(-k alpha),
  // three terms; the real-axis integral cannot reach these x.
  auto series = [](double x, double alpha) {
    double sum = 0.0;
    for (int k = 1; k <= 3; ++k) {
      const double ka = k * alpha;
      sum += ((k % 2 == 1) ? 1.0 : -1.0) * std::tgamma(ka) / std::tgamma(k + 1.0) *
             std::sin(ka * kPi / 2.0) * std::pow(x, -ka);
    }
    return sum / kPi;
  };
  for (double x : {1e3, 1e6, 1e10}) {
    EXPECT_NEAR((1.0 - stable_cdf(x, 0.5)) / series(x, 0.5), 1.0, 1e-6) << x;
  }
  for (double x : {50.0, 1e3}) {
    EXPECT_NEAR((1.0 - stable_cdf(x, 1.5)) / series(x, 1.5), 1.0, 1e-4) << x;
  }
}

TEST(StableCdfOracle, SymmetryMonotonicityScalingAndDensity) {
  for (double alpha : {0.5, 1.5, 1.9}) {
    double previous = 0.0;
    for (double x = -40.0; x <= 40.0; x += 0.25) {
      const double f = stable_cdf(x, alpha);
      EXPECT_NEAR(f + stable_cdf(-x, alpha), 1.0, 1e-14);
      EXPECT_GE(f, previous);
      previous = f;
    }
    // gamma scales x by gamma^(1/alpha).
    for (double gamma : {0.3, 2.7}) {
      for (double x : {0.2, 1.7, 9.0}) {
        EXPECT_NEAR(stable_cdf(x, alpha, gamma),
                    stable_cdf(x / std::pow(gamma, 1.0 / alpha), alpha), 1e-12);
      }
    }
    // The density is the derivative of the CDF.
    for (double x : {0.3, 1.0, 4.0}) {
      const double h = 1e-4;
      EXPECT_NEAR((stable_cdf(x + h, alpha) - stable_cdf(x - h, alpha)) / (2.0 * h),
                  stable_pdf(x, alpha), 1e-7);
    }
  }
  EXPECT_EQ(stable_cdf(0.0, 0.7), 0.5);
  EXPECT_EQ(stable_cdf(kInf, 0.7), 1.0);
  EXPECT_EQ(stable_cdf(-kInf, 0.7), 0.0);
  EXPECT_TRUE(std::isnan(stable_cdf(1.0, 0.0)));
  EXPECT_TRUE(std::isnan(stable_cdf(1.0, 2.5)));
  EXPECT_TRUE(std::isnan(stable_cdf(kNaN, 1.0)));
}

TEST(StableCdfOracle, Quantile) {
  for (double p : {0.01, 0.3, 0.75, 0.999}) {
    EXPECT_NEAR(stable_quantile(p, 1.0), std::tan(kPi * (p - 0.5)),
                1e-8 * (1.0 + std::abs(std::tan(kPi * (p - 0.5)))));
    for (double alpha : {0.5, 1.5}) {
      EXPECT_NEAR(stable_cdf(stable_quantile(p, alpha), alpha), p, 1e-12);
    }
  }
}

TEST(StableCdfOracle, KsDistanceOnKnownSamples) {
  const auto uniform = [](double x) { return std::clamp(x, 0.0, 1.0); };
  // One point at 0.5: D = 0.5. Three points at 0.1, 0.2, 0.9: D = max(2/3 - 0.2, 0.9 - 2/3).
  EXPECT_DOUBLE_EQ(ks_distance({0.5}, uniform).lower, 0.5);
  const KsBounds d = ks_distance({0.1, 0.2, 0.9}, uniform);
  EXPECT_DOUBLE_EQ(d.lower, 2.0 / 3.0 - 0.2);
  EXPECT_DOUBLE_EQ(d.upper, d.lower);
  // With a stride the bracket holds the exact value.
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = std::pow((static_cast<double>(i) + 0.5) / 1000.0, 1.1);
  }
  const double exact = ks_distance(x, uniform).lower;
  for (std::size_t stride : {2u, 7u, 50u}) {
    const KsBounds b = ks_distance(x, uniform, stride);
    EXPECT_LE(b.lower, exact);
    EXPECT_GE(b.upper, exact);
    EXPECT_LE(b.upper - b.lower, 2.0 * static_cast<double>(stride) / 1000.0);
  }
}

// ---- CMS against the oracle --------------------------------------------------------------

class CmsLaw : public ::testing::TestWithParam<double> {};

TEST_P(CmsLaw, KolmogorovSmirnovAgainstEq1) {
  const double alpha = GetParam();
  Rng rng(0xC0FFEE + static_cast<uint64_t>(alpha * 10.0));
  const auto z = sorted_sample(kKsSamples, rng, [alpha](Rng& r) { return sample_cms(alpha, r); });
  const double critical = ks_critical_1pct(kKsSamples);
  const KsBounds d = ks_distance(z, stable_law(alpha), kKsStride);
  EXPECT_LT(d.upper, critical) << "D in [" << d.lower << ", " << d.upper << "]";
  // The test has power: the same sample is rejected against a neighbouring alpha and against
  // twice the scale.
  const double wrong_alpha = alpha + 0.2 <= 2.0 ? alpha + 0.2 : alpha - 0.2;
  EXPECT_GT(ks_distance(z, stable_law(wrong_alpha), 20).lower, critical)
      << "alpha " << wrong_alpha << " not rejected";
  EXPECT_GT(ks_distance(z, stable_law(alpha, 2.0), 20).lower, critical) << "gamma 2 not rejected";
}

TEST_P(CmsLaw, AlwaysFinite) {
  const double alpha = GetParam();
  Rng rng(77);
  for (int i = 0; i < 100000; ++i) ASSERT_TRUE(std::isfinite(sample_cms(alpha, rng)));
}

INSTANTIATE_TEST_SUITE_P(Alphas, CmsLaw, ::testing::Values(0.5, 1.0, 1.5, 1.9, 2.0), alpha_name);

// ---- Tail exponent -----------------------------------------------------------------------

// Hill on the top 1%. Its bias grows as alpha -> 2 (the stable tail has a second-order term
// x^(-2 alpha)); at alpha = 1.5 it reads ~3% high, so alpha <= 1.5 only.
TEST(TailIndex, CmsHillEstimate) {
  for (double alpha : {0.5, 1.0, 1.5}) {
    Rng rng(4242 + static_cast<uint64_t>(alpha * 10.0));
    std::vector<double> z(200000);
    for (double& v : z) v = sample_cms(alpha, rng);
    const double estimate = hill_tail_index(z, 2000);
    EXPECT_NEAR(estimate / alpha, 1.0, 0.10) << "alpha " << alpha << " Hill " << estimate;
  }
}

// The paper's form has the same tail index: v = a / |b|^(1/alpha) has
// P(|v| > t) ~ sqrt(2/pi) E|a|^alpha t^(-alpha), and so has the sum of eq. 11.
TEST(TailIndex, PaperMantegnaHillEstimate) {
  for (double alpha : {0.5, 1.0, 1.5}) {
    Rng rng(5151 + static_cast<uint64_t>(alpha * 10.0));
    std::vector<double> z(50000);
    for (double& v : z) v = sample_mantegna(alpha, 100, rng);
    const double estimate = hill_tail_index(z, 500);
    EXPECT_NEAR(estimate / alpha, 1.0, 0.15) << "alpha " << alpha << " Hill " << estimate;
  }
}

// ---- Truncated power law -----------------------------------------------------------------

// Written here from the density l^-mu on [l_min, l_max], independently of power_law_cdf.
double power_law_reference_cdf(double l, double mu, double l_min, double l_max) {
  if (l <= l_min) return 0.0;
  if (l >= l_max) return 1.0;
  const double tail_max = std::isinf(l_max) ? 0.0 : std::pow(l_max, 1.0 - mu);
  return (std::pow(l_min, 1.0 - mu) - std::pow(l, 1.0 - mu)) /
         (std::pow(l_min, 1.0 - mu) - tail_max);
}

TEST(PowerLaw, KolmogorovSmirnovAgainstClosedForm) {
  struct Case {
    double mu;
    double l_min;
    double l_max;
  };
  const Case cases[] = {{2.0, 1.0, kInf}, {2.5, 1.0, 100.0}, {1.5, 0.5, 1e3}, {3.0, 0.2, kInf}};
  const double critical = ks_critical_1pct(kKsSamples);
  uint64_t seed = 900;
  for (const Case& c : cases) {
    Rng rng(seed++);
    const auto z = sorted_sample(
        kKsSamples, rng, [&c](Rng& r) { return sample_power_law(c.mu, c.l_min, c.l_max, r); });
    EXPECT_GE(z.front(), c.l_min);
    EXPECT_LE(z.back(), c.l_max);
    EXPECT_TRUE(std::isfinite(z.back()));
    auto reference = [&c](double mu) {
      return [&c, mu](double l) { return power_law_reference_cdf(l, mu, c.l_min, c.l_max); };
    };
    const double d = ks_distance(z, reference(c.mu)).lower;
    EXPECT_LT(d, critical) << "mu " << c.mu << " l_max " << c.l_max;
    EXPECT_GT(ks_distance(z, reference(c.mu + 0.1)).lower, critical) << "mu + 0.1 not rejected";
    for (double l : {c.l_min, c.l_min * 1.5, c.l_min * 10.0, 50.0, 1e4}) {
      EXPECT_NEAR(power_law_cdf(l, c.mu, c.l_min, c.l_max),
                  power_law_reference_cdf(l, c.mu, c.l_min, c.l_max), 1e-12);
    }
  }
}

// ---- The paper's n = 100 Mantegna form against the exact law ----------------------------

// KS distance of one sample against F(.; alpha, gamma) for many gamma at the cost of one set
// of oracle calls: with c = gamma^(1/alpha), F(x; alpha, gamma) = F(x / c; alpha, 1), so
// D(gamma) = sup_y |F_n(c y) - F(y; alpha, 1)|, bracketed on a fixed grid y_j by monotonicity.
class ScaleScan {
 public:
  ScaleScan(const std::vector<double>& sorted, double alpha, std::vector<double> grid)
      : sorted_(sorted), alpha_(alpha), grid_(std::move(grid)), cdf_(grid_.size()) {
    std::sort(grid_.begin(), grid_.end());
    for (std::size_t j = 0; j < grid_.size(); ++j) cdf_[j] = stable_cdf(grid_[j], alpha_);
  }

  KsBounds at(double gamma) const {
    const double c = std::pow(gamma, 1.0 / alpha_);
    const auto n = static_cast<double>(sorted_.size());
    // F_n(c y) and F_n((c y)^-).
    auto at_or_below = [&](double y) {
      return static_cast<double>(std::upper_bound(sorted_.begin(), sorted_.end(), c * y) -
                                 sorted_.begin()) /
             n;
    };
    auto below = [&](double y) {
      return static_cast<double>(std::lower_bound(sorted_.begin(), sorted_.end(), c * y) -
                                 sorted_.begin()) /
             n;
    };
    const std::size_t m = grid_.size();
    KsBounds d{0.0, 0.0};
    std::vector<double> g(m), g_minus(m);
    for (std::size_t j = 0; j < m; ++j) {
      g[j] = at_or_below(grid_[j]);
      g_minus[j] = below(grid_[j]);
      d.lower = std::max({d.lower, std::abs(g[j] - cdf_[j]), std::abs(g_minus[j] - cdf_[j])});
    }
    d.upper = std::max({d.lower, g_minus[0], cdf_[0], 1.0 - g[m - 1], 1.0 - cdf_[m - 1]});
    for (std::size_t j = 0; j + 1 < m; ++j) {
      d.upper = std::max({d.upper, g_minus[j + 1] - cdf_[j], cdf_[j + 1] - g[j]});
    }
    return d;
  }

 private:
  const std::vector<double>& sorted_;
  double alpha_;
  std::vector<double> grid_;
  std::vector<double> cdf_;
};

struct MantegnaMeasurement {
  double alpha;
  KsBounds d_gamma1;      // KS D against the exact law, gamma = 1
  double gamma_median;    // gamma whose median of |X| is the sample's
  double gamma_star;      // gamma minimising D (log grid, to 0.1%)
  KsBounds d_gamma_star;  // D against gamma_star
};

MantegnaMeasurement measure_mantegna(double alpha, std::size_t n) {
  Rng rng(0x3A17E6A + static_cast<uint64_t>(alpha * 10.0));
  const auto z = sorted_sample(n, rng, [alpha](Rng& r) { return sample_mantegna(alpha, 100, r); });
  MantegnaMeasurement m{};
  m.alpha = alpha;
  // The median of |X| scales as gamma^(1/alpha); at gamma = 1 it is the 0.75 quantile.
  const double c_median = median_abs(z) / stable_quantile(0.75, alpha);
  m.gamma_median = std::pow(c_median, alpha);
  // Grid: every 8th order statistic, brought to unit scale, so that F steps by ~4e-4.
  std::vector<double> grid;
  for (std::size_t k = 0; k < n; k += 8) grid.push_back(z[k] / c_median);
  const ScaleScan scan(z, alpha, std::move(grid));
  m.d_gamma1 = scan.at(1.0);
  // Steps of 1% over [gamma_median / 1.5, 1.5 gamma_median], then of 0.1% around the best.
  m.d_gamma_star = {1.0, 1.0};
  auto scan_around = [&](double centre, double step, int half_width) {
    for (int i = -half_width; i <= half_width; ++i) {
      const double gamma = centre * std::pow(step, i);
      const KsBounds d = scan.at(gamma);
      if (d.upper < m.d_gamma_star.upper) {
        m.gamma_star = gamma;
        m.d_gamma_star = d;
      }
    }
  };
  scan_around(m.gamma_median, 1.01, 41);
  scan_around(m.gamma_star, 1.001, 10);
  return m;
}

// Measured with the seeds above, n = 20000; the table is in docs/step-lengths.md. Over eight
// other seeds D moved by <= 0.01 (8%) and gamma* by <= 9%, inside the tolerances below.
// Mantegna's sigma(alpha) scaling of a would move gamma* by 20% or more (sigma(1) = 1), and
// n = 50 instead of 100 moves it by 13% at alpha = 2.
TEST(MantegnaPaperForm, DistanceFromExactLawIsPinned) {
  struct Pinned {
    double alpha;
    double d_gamma1;
    double gamma_star;
    double d_gamma_star;
  };
  const Pinned pinned[] = {
      {0.5, 0.0388, 0.8308, 0.0105}, {1.0, 0.0071, 1.0150, 0.0058}, {1.5, 0.0605, 1.5285, 0.0058},
      {1.9, 0.1119, 2.5091, 0.0138}, {2.0, 0.1289, 3.1366, 0.0145},
  };
  const double critical = ks_critical_1pct(kKsSamples);
  std::ostringstream table;
  table << std::fixed << std::setprecision(4) << "paper's Mantegna form, n = 100 terms, "
        << kKsSamples << " samples; 1% critical D = " << critical << "\n"
        << "alpha | D at gamma = 1  | gamma (median) | gamma* (min D) | D at gamma*\n";
  for (const Pinned& p : pinned) {
    const MantegnaMeasurement m = measure_mantegna(p.alpha, kKsSamples);
    table << std::setprecision(1) << p.alpha << "   | " << std::setprecision(4) << m.d_gamma1.lower
          << "-" << m.d_gamma1.upper << " | " << m.gamma_median << "         | " << m.gamma_star
          << "         | " << m.d_gamma_star.lower << "-" << m.d_gamma_star.upper << "\n";
    EXPECT_NEAR(m.d_gamma1.upper, p.d_gamma1, std::max(0.01, 0.15 * p.d_gamma1))
        << "alpha " << p.alpha;
    EXPECT_NEAR(m.gamma_star / p.gamma_star, 1.0, 0.12) << "alpha " << p.alpha;
    EXPECT_NEAR(m.d_gamma_star.upper, p.d_gamma_star, 0.01) << "alpha " << p.alpha;
    std::ostringstream row;
    row << m.d_gamma1.upper << " " << m.gamma_median << " " << m.gamma_star << " "
        << m.d_gamma_star.upper;
    RecordProperty("alpha_" + std::to_string(static_cast<int>(p.alpha * 10.0)), row.str());
    // alpha = 1 is exact: a / |b| is Cauchy and the mean of Cauchy variates is Cauchy.
    if (p.alpha == 1.0) {
      EXPECT_LT(m.d_gamma1.upper, critical);
    } else {
      EXPECT_GT(m.d_gamma1.lower, 2.0 * critical) << "alpha " << p.alpha;
    }
    // alpha = 2: v = a / |b|^(1/2) has infinite variance, so no scale makes the sum Gaussian.
    if (p.alpha == 2.0) {
      EXPECT_GT(m.d_gamma_star.lower, critical);
    }
  }
  std::cout << table.str();
}

// ---- sample_step_m and validate ----------------------------------------------------------

StepLengthParams params_for(StepGenerator g, double alpha = 1.0) {
  StepLengthParams p;
  p.generator = g;
  p.alpha = alpha;
  return p;
}

TEST(StepLength, AlwaysFiniteAndWithinTheCap) {
  std::vector<StepLengthParams> all = {
      params_for(StepGenerator::kMantegna, 0.5), params_for(StepGenerator::kMantegna, 2.0),
      params_for(StepGenerator::kCms, 0.3),      params_for(StepGenerator::kCms, 1.9),
      params_for(StepGenerator::kPowerLaw),      params_for(StepGenerator::kFixed)};
  StepLengthParams infinite_power_law = params_for(StepGenerator::kPowerLaw);
  infinite_power_law.mu = 1.1;
  infinite_power_law.power_law_max = kInf;
  all.push_back(infinite_power_law);
  Rng rng(31337);
  for (StepLengthParams& p : all) {
    p.length_unit_m = 0.5;
    validate(p);
    for (int i = 0; i < 20000; ++i) {
      const double step = sample_step_m(p, rng);
      ASSERT_TRUE(std::isfinite(step)) << to_string(p.generator);
      ASSERT_GE(step, 0.0) << to_string(p.generator);
      ASSERT_LE(step, p.max_step_m) << to_string(p.generator);
    }
  }
}

TEST(StepLength, IsAbsoluteRawValueTimesUnitCapped) {
  for (StepGenerator g :
       {StepGenerator::kMantegna, StepGenerator::kCms, StepGenerator::kPowerLaw}) {
    StepLengthParams p = params_for(g, 0.8);
    p.length_unit_m = 0.25;
    p.max_step_m = 3.0;
    Rng a(99);
    Rng b(99);
    int capped = 0;
    for (int i = 0; i < 5000; ++i) {
      const double expected = std::min(std::abs(sample_raw(p, b)) * p.length_unit_m, p.max_step_m);
      const double step = sample_step_m(p, a);
      ASSERT_EQ(step, expected) << to_string(g);
      capped += step == p.max_step_m ? 1 : 0;
    }
    EXPECT_GT(capped, 0) << to_string(g) << ": the cap was never reached";
  }
}

TEST(StepLength, CappedFractionMatchesTheStableTail) {
  // cms, alpha = 0.5, unit 1 m, cap 28.28 m: P(|z| >= 28.28) = 2 (1 - F(28.28)) ~ 0.15.
  StepLengthParams p = params_for(StepGenerator::kCms, 0.5);
  const double expected = 2.0 * (1.0 - stable_cdf(p.max_step_m, 0.5));
  Rng rng(2718);
  const int n = 40000;
  int capped = 0;
  for (int i = 0; i < n; ++i) capped += sample_step_m(p, rng) == p.max_step_m ? 1 : 0;
  const double sigma = std::sqrt(expected * (1.0 - expected) / n);
  EXPECT_NEAR(static_cast<double>(capped) / n, expected, 4.0 * sigma);
}

TEST(StepLength, FixedGeneratorGivesTheFixedStep) {
  StepLengthParams p = params_for(StepGenerator::kFixed);
  p.fixed_step_m = 2.5;
  Rng rng(5);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(sample_step_m(p, rng), 2.5);
  EXPECT_EQ(sample_raw(p, rng), 1.0);
}

TEST(StepLength, ValidateRejectsOutOfRangeAndNaN) {
  EXPECT_NO_THROW(validate(StepLengthParams{}));
  auto rejects = [](auto mutate) {
    StepLengthParams p;
    mutate(p);
    EXPECT_THROW(validate(p), std::invalid_argument);
  };
  rejects([](StepLengthParams& p) { p.alpha = 0.0; });
  rejects([](StepLengthParams& p) { p.alpha = -1.0; });
  rejects([](StepLengthParams& p) { p.alpha = 2.5; });
  rejects([](StepLengthParams& p) { p.alpha = kNaN; });
  rejects([](StepLengthParams& p) { p.mu = 1.0; });
  rejects([](StepLengthParams& p) { p.mu = kNaN; });
  rejects([](StepLengthParams& p) { p.mantegna_n = 0; });
  rejects([](StepLengthParams& p) { p.power_law_min = 0.0; });
  rejects([](StepLengthParams& p) { p.power_law_min = kNaN; });
  rejects([](StepLengthParams& p) { p.power_law_max = kNaN; });
  rejects([](StepLengthParams& p) { p.power_law_max = p.power_law_min; });
  rejects([](StepLengthParams& p) { p.length_unit_m = kNaN; });
  rejects([](StepLengthParams& p) { p.length_unit_m = 0.0; });
  rejects([](StepLengthParams& p) { p.max_step_m = kNaN; });
  rejects([](StepLengthParams& p) { p.max_step_m = kInf; });
  rejects([](StepLengthParams& p) { p.fixed_step_m = kNaN; });
  rejects([](StepLengthParams& p) { p.fixed_step_m = p.max_step_m * 2.0; });
  StepLengthParams edge;
  edge.alpha = 2.0;
  edge.power_law_max = kInf;
  EXPECT_NO_THROW(validate(edge));
}

TEST(StepLength, MeanStepOfTheCauchyWalkMatchesItsClosedForm) {
  // alpha = 1: the paper's Mantegna form is exactly the standard Cauchy law (a / |b| of two
  // normals, and a mean of Cauchy variables is Cauchy), and so is CMS. With the cap c,
  // E[min(|X|, c)] = ln(1 + c^2) / pi + c (1 - 2 atan(c) / pi).
  StepLengthParams p;
  p.alpha = 1.0;
  p.max_step_m = 28.28;
  const double c = p.max_step_m;
  const double expected = std::log1p(c * c) / std::numbers::pi + c * (1.0 - 2.0 * std::atan(c) / std::numbers::pi);
  // Standard error of the estimate: sd(min(|X|, c)) / sqrt(n) = 5.2 / 316 = 0.017.
  for (StepGenerator g : {StepGenerator::kMantegna, StepGenerator::kCms}) {
    p.generator = g;
    EXPECT_NEAR(mean_step_m(p), expected, 0.06) << to_string(g);
    EXPECT_EQ(mean_step_m(p), mean_step_m(p)) << "remembered, the same bits";
  }
  p.length_unit_m = 2.0;  // twice the unit: twice the uncapped part
  p.max_step_m = 2.0 * c;
  EXPECT_NEAR(mean_step_m(p), 2.0 * expected, 0.12);
  p.generator = StepGenerator::kFixed;
  p.fixed_step_m = 1.25;
  EXPECT_EQ(mean_step_m(p), 1.25);
}

TEST(StepLength, GeneratorNames) {
  for (StepGenerator g : {StepGenerator::kMantegna, StepGenerator::kCms, StepGenerator::kPowerLaw,
                          StepGenerator::kFixed}) {
    EXPECT_EQ(step_generator_from_string(to_string(g)), g);
  }
  EXPECT_EQ(to_string(StepGenerator::kPowerLaw), "power-law");
  EXPECT_THROW(step_generator_from_string("levy"), std::invalid_argument);
  EXPECT_THROW(step_generator_from_string(""), std::invalid_argument);
}

}  // namespace
}  // namespace levyswarm::agents
