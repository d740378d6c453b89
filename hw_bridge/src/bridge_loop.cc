#include "levyswarm/hw_bridge/bridge_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace levyswarm::hw_bridge {

namespace {

void require(bool ok, const char* field, const char* range) {
  if (!ok) throw std::invalid_argument(std::string("bridge.") + field + " must be " + range);
}

}  // namespace

void validate(const BridgeParams& p) {
  require(std::isfinite(p.rate_hz) && p.rate_hz >= 0.5 && p.rate_hz <= 1000, "rate_hz", "in [0.5, 1000]");
  require(std::isfinite(p.command_timeout_s) && p.command_timeout_s > 0 && p.command_timeout_s <= 60,
          "command_timeout_s", "in (0, 60]");
  require(std::isfinite(p.world_timeout_s) && p.world_timeout_s > 0 && p.world_timeout_s <= 60,
          "world_timeout_s", "in (0, 60]");
  require(std::isfinite(p.max_linear_mps) && p.max_linear_mps >= 0, "max_linear_mps", ">= 0");
  require(std::isfinite(p.max_angular_radps) && p.max_angular_radps >= 0, "max_angular_radps", ">= 0");
  require(std::isfinite(p.max_vertical_mps) && p.max_vertical_mps >= 0, "max_vertical_mps", ">= 0");
}

const char* to_string(MotorState s) {
  switch (s) {
    case MotorState::kCommanded: return "commanded";
    case MotorState::kNoCommandYet: return "no command yet";
    case MotorState::kCommandTimeout: return "no command within the timeout";
    case MotorState::kBusLost: return "no command publisher on the bus";
    case MotorState::kWorldLost: return "the world's clock went silent";
  }
  return "?";
}

BridgeLoop::BridgeLoop(const BridgeParams& params)
    : params_(params),
      timeout_ns_(std::llround(params.command_timeout_s * 1e9)),
      world_timeout_ns_(std::llround(params.world_timeout_s * 1e9)) {
  validate(params_);
}

BridgeLoop::FrameId BridgeLoop::next_frame(int64_t now_ns) {
  // Stamps only grow, even if the wall clock steps back.
  if (last_stamp_ns_ && now_ns <= *last_stamp_ns_) now_ns = *last_stamp_ns_ + 1;
  if (!first_stamp_ns_) first_stamp_ns_ = now_ns;
  last_stamp_ns_ = now_ns;
  ++counters_.frames;
  return {next_step_++, now_ns};
}

void LatencyHistogram::add(int64_t age_ns) {
  const int64_t ms = std::clamp<int64_t>(age_ns / 1000000, 0, static_cast<int64_t>(bins_ms.size()) - 1);
  ++bins_ms[static_cast<std::size_t>(ms)];
  ++count;
}

double LatencyHistogram::quantile_ms(double q) const {
  if (count == 0) return 0.0;
  const auto rank = static_cast<uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count)));
  uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_ms.size(); ++i) {
    seen += bins_ms[i];
    if (seen >= std::max<uint64_t>(rank, 1)) return static_cast<double>(i + 1);
  }
  return static_cast<double>(bins_ms.size());
}

bool BridgeLoop::offer(const BodyCommand& c, int64_t answers_ns, int64_t now_ns) {
  if (!std::isfinite(c.linear_mps) || !std::isfinite(c.angular_radps) || !std::isfinite(c.vertical_mps) ||
      !first_stamp_ns_ || answers_ns < *first_stamp_ns_ || answers_ns > *last_stamp_ns_) {
    // Includes a command a previous session's agent left behind (transient local).
    ++counters_.rejected;
    return false;
  }
  if (now_ns - answers_ns > timeout_ns_) {
    ++counters_.stale;
    return false;
  }
  BodyCommand k;
  k.linear_mps = std::clamp(c.linear_mps, -params_.max_linear_mps, params_.max_linear_mps);
  k.angular_radps = std::clamp(c.angular_radps, -params_.max_angular_radps, params_.max_angular_radps);
  k.vertical_mps = std::clamp(c.vertical_mps, -params_.max_vertical_mps, params_.max_vertical_mps);
  latest_ = Latest{k, now_ns};
  ++counters_.commands;
  counters_.sense_to_act.add(now_ns - answers_ns);
  return true;
}

std::optional<int64_t> BridgeLoop::next_deadline_ns() const {
  std::optional<int64_t> next;
  auto earliest = [&](int64_t t) { next = next ? std::min(*next, t) : t; };
  if (latest_) earliest(latest_->received_ns + timeout_ns_ + 1);
  if (world_heard_ns_ && state_ != MotorState::kWorldLost) earliest(*world_heard_ns_ + world_timeout_ns_ + 1);
  return next;
}

BodyCommand BridgeLoop::decide(int64_t now_ns, bool bus_alive) {
  MotorState next;
  // A dead world first: its agents may live on and command a swarm that no longer runs.
  if (world_heard_ns_ && now_ns - *world_heard_ns_ > world_timeout_ns_)
    next = MotorState::kWorldLost;
  else if (!latest_)
    next = MotorState::kNoCommandYet;
  else if (!bus_alive)
    next = MotorState::kBusLost;
  else if (now_ns - latest_->received_ns > timeout_ns_)
    next = MotorState::kCommandTimeout;
  else
    next = MotorState::kCommanded;
  // Once stopped, the robot stays still until a fresh command comes (and, for a lost world,
  // until its clock is heard again); one stop counts once however long it lasts.
  if (next == MotorState::kBusLost || next == MotorState::kCommandTimeout ||
      next == MotorState::kWorldLost) {
    if (next != state_) ++counters_.watchdog_stops;
    latest_.reset();
  }
  state_ = next;
  return next == MotorState::kCommanded ? latest_->command : BodyCommand{};
}

}  // namespace levyswarm::hw_bridge
