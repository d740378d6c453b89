#include "levyswarm/hw_bridge/aseba_failsafe.h"

#include <algorithm>
#include <cmath>

namespace levyswarm::hw_bridge::aseba {

namespace {

// Aseba bytecodes (common/consts.h): the opcode in the top 4 bits, a 12-bit argument below.
constexpr uint16_t kStop = 0x0000, kSmallImmediate = 0x1000, kLoad = 0x3000, kStore = 0x4000,
                   kBinary = 0x8000, kJump = 0x9000, kConditionalBranch = 0xA000;
constexpr uint16_t kOpAdd = 0x2, kOpSub = 0x3, kOpBiggerThan = 0xC;
constexpr uint16_t kEventInit = 0xFFFF;
constexpr uint16_t kMaxAddress = 0x0FFF;  // LOAD / STORE take a 12-bit address

}  // namespace

std::optional<FailsafeLayout> failsafe_layout(const NodeDescription& d, std::string& error) {
  FailsafeLayout l;
  auto var = [&](const char* name, uint16_t& at) {
    auto it = d.variables.find(name);
    if (it == d.variables.end()) {
      error = "node '" + d.name + "' has no variable " + name + " for the failsafe program";
      return false;
    }
    at = it->second.first;
    return true;
  };
  if (!var("timer.period", l.timer_period) || !var("motor.left.target", l.left_target) ||
      !var("motor.right.target", l.right_target))
    return std::nullopt;
  const auto timer = d.local_event_id("timer0");
  if (!timer) {
    error = "node '" + d.name + "' has no timer0 event for the failsafe program";
    return std::nullopt;
  }
  l.timer_event = *timer;
  l.first_free = d.free_variable_index;
  if (l.first_free + kFailsafeVariables > d.variables_size || l.fs_ticks() > kMaxAddress) {
    error = "node '" + d.name + "' has no room for the failsafe program's " +
            std::to_string(kFailsafeVariables) + " variables (" + std::to_string(d.variables_size) +
            " words, " + std::to_string(l.first_free) + " used)";
    return std::nullopt;
  }
  if (d.bytecode_size != 0 && failsafe_bytecode(l, 50).size() > d.bytecode_size) {
    error = "node '" + d.name + "' has no room for the failsafe program's bytecode";
    return std::nullopt;
  }
  return l;
}

std::string failsafe_source(int tick_ms) {
  // The variable order is the layout's (the compiler allocates them in order).
  return "var fs_left\n"
         "var fs_right\n"
         "var fs_ttl\n"
         "var fs_ticks\n"
         "timer.period[0] = " + std::to_string(tick_ms) + "\n"
         "onevent timer0\n"
         "fs_ticks = fs_ticks + 1\n"
         "if fs_ttl > 0 then\n"
         "  fs_ttl = fs_ttl - 1\n"
         "  motor.left.target = fs_left\n"
         "  motor.right.target = fs_right\n"
         "else\n"
         "  motor.left.target = 0\n"
         "  motor.right.target = 0\n"
         "end\n";
}

std::vector<uint16_t> failsafe_bytecode(const FailsafeLayout& l, int tick_ms) {
  auto load = [](uint16_t a) { return static_cast<uint16_t>(kLoad | a); };
  auto store = [](uint16_t a) { return static_cast<uint16_t>(kStore | a); };
  auto imm = [](int v) { return static_cast<uint16_t>(kSmallImmediate | (v & 0x0FFF)); };
  constexpr uint16_t kTimerAt = 5;  // after the vector table: size word + two (event, address) pairs
  std::vector<uint16_t> code{
      5, l.timer_event, kTimerAt, kEventInit, 0 /* init's address, below */,
      // onevent timer0
      load(l.fs_ticks()), imm(1), kBinary | kOpAdd, store(l.fs_ticks()),
      load(l.fs_ttl()), imm(0), kConditionalBranch | kOpBiggerThan, 11,  // if false: to the else
      load(l.fs_ttl()), imm(1), kBinary | kOpSub, store(l.fs_ttl()),
      load(l.fs_left()), store(l.left_target), load(l.fs_right()), store(l.right_target),
      kJump | 5,  // over the else, to the STOP
      imm(0), store(l.left_target), imm(0), store(l.right_target),
      kStop};
  code[4] = static_cast<uint16_t>(code.size());
  // init: timer.period[0] = tick_ms
  code.insert(code.end(), {imm(tick_ms), store(l.timer_period), kStop});
  return code;
}

int failsafe_ttl_ticks(double heartbeat_timeout_s, int tick_ms) {
  // Zeroed at the (ttl + 1)-th tick after the refresh, the first of which comes within a tick.
  const double ticks = heartbeat_timeout_s * 1000.0 / tick_ms;
  return std::max(1, static_cast<int>(std::floor(ticks + 1e-9)) - 1);
}

}  // namespace levyswarm::hw_bridge::aseba
