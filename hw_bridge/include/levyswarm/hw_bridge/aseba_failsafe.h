#pragma once
// The failsafe program the Thymio driver loads on the robot at connect: the robot's own timer
// zeroes the motors unless the bridge refreshed a heartbeat lately, so a dead bridge, host or
// link stops the body without anyone's help. The bridge writes the motors only through it.
//
// Assembled here from the node's own description (the addresses differ between firmwares), word
// for word what Debian's Aseba compiler makes of failsafe_source() (tests/unit/hw_bridge/
// aseba_failsafe_test.cc compiles it with libasebacompiler and compares). Pure: no sockets.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "levyswarm/hw_bridge/aseba.h"

namespace levyswarm::hw_bridge::aseba {

/// Where the program reads and writes, in words of the node's variable memory.
struct FailsafeLayout {
  uint16_t timer_event = 0;    ///< event id of timer0
  uint16_t timer_period = 0;   ///< address of timer.period[0], in ms
  uint16_t left_target = 0;    ///< motor.left.target
  uint16_t right_target = 0;   ///< motor.right.target
  /// The program's own variables, one after another from here: fs_left, fs_right, fs_ttl,
  /// fs_ticks (as the compiler allocates them, after the named variables).
  uint16_t first_free = 0;
  uint16_t fs_left() const { return first_free; }
  uint16_t fs_right() const { return static_cast<uint16_t>(first_free + 1); }
  uint16_t fs_ttl() const { return static_cast<uint16_t>(first_free + 2); }
  uint16_t fs_ticks() const { return static_cast<uint16_t>(first_free + 3); }
};
inline constexpr uint16_t kFailsafeVariables = 4;
/// Limits of the timer tick, in ms (a small immediate holds up to 2047).
inline constexpr int kFailsafeMinTickMs = 5, kFailsafeMaxTickMs = 1000;

/// The layout on this node; nullopt with error set when the node lacks a variable or event the
/// program needs, or has no room for it.
std::optional<FailsafeLayout> failsafe_layout(const NodeDescription& d, std::string& error);

/// The program's source in Aseba's language, with the tick period in ms.
std::string failsafe_source(int tick_ms);

/// The bytecode (event vector table, timer0 handler, init) for the layout.
std::vector<uint16_t> failsafe_bytecode(const FailsafeLayout& layout, int tick_ms);

/// fs_ttl for a heartbeat timeout: the motors keep the command for this many timer ticks after
/// a refresh and are zeroed at the next one, so at most heartbeat_timeout_s after it (>= 1).
int failsafe_ttl_ticks(double heartbeat_timeout_s, int tick_ms);

}  // namespace levyswarm::hw_bridge::aseba
