#include "link_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace levyswarm::link {
namespace {

constexpr int64_t kMs = 1000000;

std::vector<double> waits_ms(const Direction& d, int n, uint64_t seed = 7) {
  LinkModel dut(d, seed);
  std::vector<double> w;
  for (int i = 0; i < n; ++i) {
    const int64_t now = i * 100 * kMs;  // far apart: no rate queueing
    if (const auto at = dut.release_at(now, 100)) w.push_back(static_cast<double>(*at - now) / kMs);
  }
  return w;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(LinkModel, ABareLinkLetsEveryPacketGoAtOnce) {
  for (double w : waits_ms({}, 1000)) EXPECT_EQ(w, 0.0);
}

TEST(LinkModel, ADelayWithoutJitterIsExact) {
  Direction d;
  d.delay_ms = 20.0;
  for (double w : waits_ms(d, 1000)) EXPECT_EQ(w, 20.0);
}

TEST(LinkModel, UniformJitterSpansTheStatedInterval) {
  Direction d;
  d.delay_ms = 20.0;
  d.jitter_ms = 5.0;
  const auto w = waits_ms(d, 20000);
  ASSERT_EQ(w.size(), 20000u);
  EXPECT_GE(*std::min_element(w.begin(), w.end()), 15.0);
  EXPECT_LE(*std::max_element(w.begin(), w.end()), 25.0);
  EXPECT_NEAR(quantile(w, 0.5), 20.0, 0.15);
  EXPECT_NEAR(quantile(w, 0.99), 20.0 + 0.98 * 5.0, 0.15);
}

TEST(LinkModel, NormalJitterHasTheStatedSpreadAndNeverGoesBack) {
  Direction d;
  d.delay_ms = 20.0;
  d.jitter_ms = 5.0;
  d.jitter = Jitter::kNormal;
  const auto w = waits_ms(d, 20000);
  const double n = static_cast<double>(w.size());
  double mean = 0, var = 0;
  for (double x : w) mean += x / n;
  for (double x : w) var += (x - mean) * (x - mean) / (n - 1);
  EXPECT_NEAR(mean, 20.0, 0.15);
  EXPECT_NEAR(std::sqrt(var), 5.0, 0.15);
  Direction wide = d;
  wide.jitter_ms = 50.0;
  for (double x : waits_ms(wide, 2000)) EXPECT_GE(x, 0.0);
}

TEST(LinkModel, LossDropsTheStatedShare) {
  Direction d;
  d.loss = 0.1;
  const auto w = waits_ms(d, 20000);
  const double lost = 1.0 - static_cast<double>(w.size()) / 20000.0;
  EXPECT_NEAR(lost, 0.1, 3 * std::sqrt(0.1 * 0.9 / 20000.0));
}

TEST(LinkModel, ReorderingSendsTheStatedShareAtOnce) {
  Direction d;
  d.delay_ms = 20.0;
  d.reorder = 0.25;
  const auto w = waits_ms(d, 20000);
  const double at_once = static_cast<double>(std::count(w.begin(), w.end(), 0.0)) / static_cast<double>(w.size());
  EXPECT_NEAR(at_once, 0.25, 3 * std::sqrt(0.25 * 0.75 / 20000.0));
}

TEST(LinkModel, ARateLimitSpacesBackToBackPackets) {
  Direction d;
  d.rate_kbit = 1000.0;  // 1250 bytes take 10 ms
  LinkModel dut(d, 1);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(*dut.release_at(0, 1250), (i + 1) * 10 * kMs);
  // An idle link sends a late packet at once (plus its own 10 ms).
  EXPECT_EQ(*dut.release_at(1000 * kMs, 1250), 1010 * kMs);
}

TEST(LinkModel, TheSameSeedGivesTheSameLink) {
  Direction d;
  d.delay_ms = 10.0;
  d.jitter_ms = 3.0;
  d.loss = 0.2;
  EXPECT_EQ(waits_ms(d, 500, 3), waits_ms(d, 500, 3));
  EXPECT_NE(waits_ms(d, 500, 3), waits_ms(d, 500, 4));
}

TEST(LinkModel, ParsesEveryKeyAndRefusesWhatIsNotOne) {
  const Direction d = parse_direction("delay=20,jitter=5,dist=normal,loss=0.1,reorder=0.01,rate=800");
  EXPECT_EQ(d.delay_ms, 20.0);
  EXPECT_EQ(d.jitter_ms, 5.0);
  EXPECT_EQ(d.jitter, Jitter::kNormal);
  EXPECT_EQ(d.loss, 0.1);
  EXPECT_EQ(d.reorder, 0.01);
  EXPECT_EQ(d.rate_kbit, 800.0);
  for (const char* bad : {"delay", "delay=x", "loss=1.5", "latency=3", "dist=pareto", "delay=-1", "jitter=5ms"})
    EXPECT_THROW(parse_direction(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace levyswarm::link
