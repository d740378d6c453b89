#pragma once
// Seeded random streams. Every random draw in levyswarm goes through an Rng that is passed in;
// nothing reads a global generator or the clock (DESIGN.md, "Determinism and randomness").

#include <cstdint>
#include <string_view>

namespace levyswarm {

/// Mixes a 64-bit value (SplitMix64 finaliser); used to derive independent stream seeds.
uint64_t mix64(uint64_t x);

/// FNV-1a hash of a stream name such as "world" or "beacon".
uint64_t hash_name(std::string_view name);

/// Seed of the stream (trial seed, robot id): distinct robots get unrelated streams.
uint64_t robot_stream_seed(uint64_t trial_seed, uint32_t robot_id);

/// Seed of a named stream (trial seed, name), e.g. the world's ("world").
uint64_t named_stream_seed(uint64_t trial_seed, std::string_view name);

/// xoshiro256** generator with portable distributions. The standard library's distributions
/// differ between implementations; these do not, so a run is identical on every host.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  static Rng for_robot(uint64_t trial_seed, uint32_t robot_id) {
    return Rng(robot_stream_seed(trial_seed, robot_id));
  }
  static Rng for_stream(uint64_t trial_seed, std::string_view name) {
    return Rng(named_stream_seed(trial_seed, name));
  }

  /// Next raw 64 bits.
  uint64_t next_u64();
  /// Uniform on [0, 1), 53 random bits.
  double uniform01();
  /// Uniform on (0, 1]: safe to take a log of.
  double uniform_open0();
  /// Uniform on [lo, hi) (hi itself only through rounding when |lo| >> hi - lo).
  double uniform(double lo, double hi);
  /// Standard normal by the Box-Muller transform (the paper's choice, section IV-B).
  double normal();
  /// Normal with the given mean and standard deviation.
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// Exponential with rate 1.
  double exponential();
  /// Uniform integer in [0, n), n > 0, without modulo bias.
  uint64_t below(uint64_t n);

  /// Full generator state, so observers can hash or snapshot it.
  struct State {
    uint64_t s[4];
    double spare_normal;
    bool has_spare;
  };
  const State& state() const { return state_; }

 private:
  State state_;
};

}  // namespace levyswarm
