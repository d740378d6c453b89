#pragma once
// One direction of an emulated link, as a pure function of the packets that arrive: when each
// leaves (delay, jitter, a rate limit), whether it is dropped, whether it skips the queue
// (reordering). The NFQUEUE adapter (link_emulator_main.cc) holds the packets; this decides.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <string>

namespace levyswarm::link {

enum class Jitter { kUniform, kNormal };

/// One direction's impairments. Delay d and jitter j: each packet waits d + u, with u uniform in
/// [-j, j] or normal with standard deviation j (kNormal), never less than 0.
struct Direction {
  double delay_ms = 0.0;   ///< mean one-way delay added, in milliseconds
  double jitter_ms = 0.0;  ///< uniform half-width, or normal standard deviation, in milliseconds
  Jitter jitter = Jitter::kUniform;
  double loss = 0.0;       ///< probability that a packet is dropped, in [0, 1]
  double reorder = 0.0;    ///< probability that a packet leaves at once, ahead of those held, in [0, 1]
  double rate_kbit = 0.0;  ///< serialisation rate in kbit/s; 0: unlimited
};

/// "delay=20,jitter=5,dist=normal,loss=0.1,reorder=0.01,rate=1000": any subset; throws
/// std::invalid_argument naming the bad key or value.
Direction parse_direction(const std::string& text);

class LinkModel {
 public:
  /// seed: the draws of one run are a function of it (and of the packets' order).
  LinkModel(const Direction& d, uint64_t seed);
  /// When a packet of size bytes that arrived at now_ns leaves, in ns; nothing if it is dropped.
  std::optional<int64_t> release_at(int64_t now_ns, std::size_t bytes);

 private:
  Direction d_;
  std::mt19937_64 rng_;
  int64_t link_free_ns_ = 0;  // when the rate-limited link has sent what it holds
};

}  // namespace levyswarm::link
