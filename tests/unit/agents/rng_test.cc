#include "levyswarm/agents/rng.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace levyswarm {
namespace {

// Reference SplitMix64 and xoshiro256** (Blackman and Vigna, prng.di.unimi.it), written here
// independently of rng.cc.
struct ReferenceXoshiro {
  std::array<uint64_t, 4> s{};
  explicit ReferenceXoshiro(uint64_t seed) {
    for (auto& word : s) {
      seed += 0x9E3779B97F4A7C15ULL;
      uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      word = z ^ (z >> 31);
    }
  }
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t next() {
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }
};

double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// Kolmogorov-Smirnov distance of a sample against a CDF (exact, at every order statistic).
template <class Cdf>
double ks_distance(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  const auto n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double f = cdf(x[k]);
    d = std::max({d, (static_cast<double>(k) + 1.0) / n - f, f - static_cast<double>(k) / n});
  }
  return d;
}

TEST(Rng, MatchesReferenceXoshiro256StarStar) {
  // SplitMix64's first output from seed 0 is the published 0xE220A8397B1DCDAF.
  EXPECT_EQ(ReferenceXoshiro(0).s[0], 0xE220A8397B1DCDAFULL);
  for (uint64_t seed : {0ULL, 1ULL, 0xDEADBEEFULL, ~0ULL}) {
    Rng dut(seed);
    ReferenceXoshiro reference(seed);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(dut.next_u64(), reference.next()) << seed;
  }
}

TEST(Rng, SameSeedSameSequence) {
  Rng a(20240611);
  Rng b(20240611);
  for (int i = 0; i < 10000; ++i) {
    // Interleaved so that the Box-Muller spare and the raw stream stay in step.
    ASSERT_EQ(a.normal(), b.normal());
    ASSERT_EQ(a.uniform01(), b.uniform01());
    ASSERT_EQ(a.below(37), b.below(37));
    ASSERT_EQ(a.exponential(), b.exponential());
    ASSERT_EQ(a.normal(2.0, 3.0), b.normal(2.0, 3.0));
  }
  const Rng::State& sa = a.state();
  const Rng::State& sb = b.state();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(sa.s[i], sb.s[i]);
  EXPECT_EQ(sa.has_spare, sb.has_spare);

  Rng c(20240612);
  Rng d(20240611);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += c.next_u64() == d.next_u64() ? 1 : 0;
  EXPECT_EQ(equal, 0);
}

TEST(Rng, RobotStreamsAreReproducibleDistinctAndUncorrelated) {
  constexpr uint64_t kTrialSeed = 7;
  constexpr int kRobots = 10;
  constexpr int kDraws = 10000;
  std::vector<std::vector<double>> u(kRobots, std::vector<double>(kDraws));
  std::set<uint64_t> first_values;
  for (uint32_t id = 0; id < kRobots; ++id) {
    Rng dut = Rng::for_robot(kTrialSeed, id);
    Rng again = Rng::for_robot(kTrialSeed, id);
    const uint64_t first = dut.next_u64();
    ASSERT_EQ(first, again.next_u64());
    first_values.insert(first);
    for (double& v : u[id]) v = dut.uniform01();
  }
  EXPECT_EQ(first_values.size(), static_cast<std::size_t>(kRobots));
  // For independent streams r ~ N(0, 1/10000): |r| < 0.05 is 5 sigma.
  for (int i = 0; i < kRobots; ++i) {
    for (int j = i + 1; j < kRobots; ++j) {
      EXPECT_LT(std::abs(correlation(u[i], u[j])), 0.05) << "robots " << i << ", " << j;
    }
  }
  // Lagged by one draw, neighbouring ids are no more alike.
  for (int i = 0; i + 1 < kRobots; ++i) {
    std::vector<double> x(u[i].begin(), u[i].end() - 1);
    std::vector<double> y(u[i + 1].begin() + 1, u[i + 1].end());
    EXPECT_LT(std::abs(correlation(x, y)), 0.05);
  }
}

TEST(Rng, StreamSeedsDoNotCollide) {
  std::set<uint64_t> seeds;
  for (uint64_t trial = 0; trial < 100; ++trial) {
    for (uint32_t id = 0; id < 100; ++id) seeds.insert(robot_stream_seed(trial, id));
    seeds.insert(named_stream_seed(trial, "world"));
    seeds.insert(named_stream_seed(trial, "beacon"));
  }
  EXPECT_EQ(seeds.size(), 100u * 102u);
}

TEST(Rng, NamedStreamDiffersFromRobotStreams) {
  constexpr uint64_t kTrialSeed = 11;
  Rng world = Rng::for_stream(kTrialSeed, "world");
  Rng beacon = Rng::for_stream(kTrialSeed, "beacon");
  const uint64_t w = world.next_u64();
  EXPECT_NE(w, beacon.next_u64());
  for (uint32_t id = 0; id < 100; ++id) EXPECT_NE(w, Rng::for_robot(kTrialSeed, id).next_u64());
  EXPECT_EQ(w, Rng::for_stream(kTrialSeed, "world").next_u64());
  EXPECT_NE(w, Rng::for_stream(kTrialSeed + 1, "world").next_u64());
}

TEST(Rng, UniformRangesAndMoments) {
  Rng dut(123);
  constexpr int kN = 1000000;
  double sum = 0.0, sum2 = 0.0;
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = dut.uniform01();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  // Standard errors: 0.29 / sqrt(N) = 3e-4 for the mean, 0.089 / sqrt(N) = 9e-5 for var.
  EXPECT_NEAR(mean, 0.5, 1.5e-3);
  EXPECT_NEAR(var, 1.0 / 12.0, 5e-4);
  for (int i = 0; i < 100000; ++i) {
    const double open = dut.uniform_open0();
    ASSERT_GT(open, 0.0);
    ASSERT_LE(open, 1.0);
    const double r = dut.uniform(-2.0, 3.0);
    ASSERT_GE(r, -2.0);
    ASSERT_LT(r, 3.0);
  }
}

TEST(Rng, NormalMomentsAndDistribution) {
  Rng dut(456);
  constexpr int kN = 200000;
  std::vector<double> x(kN);
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  for (double& v : x) {
    v = dut.normal();
    sum += v;
    sum2 += v * v;
    sum4 += v * v * v * v;
  }
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  // Standard errors: 1 / sqrt(N) = 2.2e-3 (mean), sqrt(2 / N) = 3.2e-3 (variance).
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(var, 1.0, 0.016);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.08);
  const double d = ks_distance(x, [](double v) { return 0.5 * std::erfc(-v / std::sqrt(2.0)); });
  EXPECT_LT(d, 1.628 / std::sqrt(kN));
  // normal(mean, stddev) is an affine map of the same stream.
  Rng a(9);
  Rng b(9);
  for (int i = 0; i < 100; ++i) ASSERT_DOUBLE_EQ(a.normal(2.0, 0.5), 2.0 + 0.5 * b.normal());
}

TEST(Rng, ExponentialDistribution) {
  Rng dut(789);
  std::vector<double> x(100000);
  for (double& v : x) {
    v = dut.exponential();
    ASSERT_GE(v, 0.0);
    ASSERT_TRUE(std::isfinite(v));
  }
  const double d = ks_distance(x, [](double v) { return v <= 0.0 ? 0.0 : 1.0 - std::exp(-v); });
  EXPECT_LT(d, 1.628 / std::sqrt(static_cast<double>(x.size())));
}

TEST(Rng, BelowIsUnbiased) {
  Rng dut(1011);
  // Chi-square against uniform counts; 0.1% critical values of chi2 with n - 1 dof.
  struct Case {
    uint64_t n;
    double critical;
  };
  for (const Case& c :
       {Case{2, 10.83}, Case{3, 13.82}, Case{5, 18.47}, Case{7, 22.46}, Case{10, 27.88}}) {
    constexpr int kDraws = 70000;
    std::vector<int> counts(c.n, 0);
    for (int i = 0; i < kDraws; ++i) {
      const uint64_t k = dut.below(c.n);
      ASSERT_LT(k, c.n);
      ++counts[k];
    }
    const double expected = static_cast<double>(kDraws) / static_cast<double>(c.n);
    double chi2 = 0.0;
    for (int count : counts) chi2 += (count - expected) * (count - expected) / expected;
    EXPECT_LT(chi2, c.critical) << "n = " << c.n;
  }
  for (int i = 0; i < 100; ++i) ASSERT_EQ(dut.below(1), 0u);
  // A range of 3 * 2^62: x mod n would land in the lower half 62.5% of the time.
  constexpr uint64_t kBig = 3ULL << 62;
  constexpr int kDraws = 100000;
  int lower_half = 0;
  for (int i = 0; i < kDraws; ++i) {
    const uint64_t k = dut.below(kBig);
    ASSERT_LT(k, kBig);
    lower_half += k < kBig / 2 ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(lower_half) / kDraws, 0.5, 0.01);
}

}  // namespace
}  // namespace levyswarm
