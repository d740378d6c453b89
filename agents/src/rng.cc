#include "levyswarm/agents/rng.h"

#include <cmath>
#include <numbers>

namespace levyswarm {
namespace {

uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

uint64_t hash_name(std::string_view name) {
  uint64_t h = 0xCBF29CE484222325ULL;
  for (unsigned char c : name) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return h;
}

uint64_t robot_stream_seed(uint64_t trial_seed, uint32_t robot_id) {
  // Two rounds of mixing so that neighbouring (seed, id) pairs do not share bits.
  return mix64(mix64(trial_seed) ^ mix64(0x524F424F54000000ULL + robot_id));
}

uint64_t named_stream_seed(uint64_t trial_seed, std::string_view name) {
  return mix64(mix64(trial_seed) ^ mix64(hash_name(name)));
}

Rng::Rng(uint64_t seed) : state_{} {
  // SplitMix64 expands the seed into xoshiro's 256-bit state (never all zero).
  uint64_t x = seed;
  for (auto& word : state_.s) {
    x += 0x9E3779B97F4A7C15ULL;
    uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    word = z ^ (z >> 31);
  }
  state_.spare_normal = 0.0;
  state_.has_spare = false;
}

uint64_t Rng::next_u64() {
  uint64_t* s = state_.s;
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

double Rng::uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double Rng::uniform_open0() { return (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

double Rng::normal() {
  if (state_.has_spare) {
    state_.has_spare = false;
    return state_.spare_normal;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform_open0()));
  const double phi = 2.0 * std::numbers::pi * uniform01();
  state_.spare_normal = r * std::sin(phi);
  state_.has_spare = true;
  return r * std::cos(phi);
}

double Rng::exponential() { return -std::log(uniform_open0()); }

uint64_t Rng::below(uint64_t n) {
  // Lemire's multiply-shift with rejection of the biased low range.
  uint64_t x = next_u64();
  __uint128_t m = static_cast<__uint128_t>(x) * n;
  auto low = static_cast<uint64_t>(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      x = next_u64();
      m = static_cast<__uint128_t>(x) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

}  // namespace levyswarm
