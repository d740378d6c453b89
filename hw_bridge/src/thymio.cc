#include "levyswarm/hw_bridge/thymio.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "socket.h"

namespace levyswarm::hw_bridge {

using Clock = std::chrono::steady_clock;

double prox_to_range(const ThymioConfig& c, double raw) {
  const auto& t = c.calibration;
  if (t.empty() || !std::isfinite(raw) || raw < t.front().first) return c.ir_max_range_m;
  if (raw >= t.back().first) return t.back().second;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (raw < t[i].first) {
      const double f = (raw - t[i - 1].first) / (t[i].first - t[i - 1].first);
      return t[i - 1].second + f * (t[i].second - t[i - 1].second);
    }
  }
  return t.back().second;
}

std::pair<int, int> wheel_targets(const ThymioConfig& c, double v, double w) {
  if (!std::isfinite(v) || !std::isfinite(w)) return {0, 0};
  double left = v * c.units_per_mps - w * c.units_per_radps;
  double right = v * c.units_per_mps + w * c.units_per_radps;
  const double biggest = std::max(std::abs(left), std::abs(right));
  if (biggest > c.max_target) {
    left *= c.max_target / biggest;
    right *= c.max_target / biggest;
  }
  return {static_cast<int>(std::lround(left)), static_cast<int>(std::lround(right))};
}

struct ThymioDriver::Link {
  internal::TcpClient tcp;
  aseba::Splitter splitter;
  std::vector<uint8_t> scratch;
};

ThymioDriver::ThymioDriver(ThymioConfig config) : config_(std::move(config)), link_(new Link) {}
ThymioDriver::~ThymioDriver() = default;

std::string ThymioDriver::describe() const {
  return (description_.name.empty() ? std::string("Thymio") : description_.name) + " node " +
         std::to_string(node_) + " at " + config_.host + ":" + std::to_string(config_.port);
}

bool ThymioDriver::send(const std::vector<uint8_t>& bytes) {
  if (!link_->tcp.open()) {
    error_ = "not connected";
    return false;
  }
  return link_->tcp.send_all(bytes, error_);
}

template <class F>
bool ThymioDriver::wait_for(F want, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    while (auto m = link_->splitter.next())
      if (want(*m)) return true;
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) {
      if (error_.empty()) error_ = "no answer from the robot within " + std::to_string(timeout_s) + " s";
      return false;
    }
    link_->scratch.clear();
    const int r = link_->tcp.receive(link_->scratch, left, error_);
    if (r < 0) return false;
    if (r > 0) link_->splitter.feed(link_->scratch.data(), link_->scratch.size());
  }
}

bool ThymioDriver::connect(double timeout_s) {
  disconnect();
  error_.clear();
  const auto start = Clock::now();
  auto remaining = [&] {
    return std::max(0.0, timeout_s - std::chrono::duration<double>(Clock::now() - start).count());
  };
  if (!link_->tcp.connect(config_.host, config_.port, timeout_s, error_)) return false;
  if (config_.node_id >= 0) {
    node_ = static_cast<uint16_t>(config_.node_id);
  } else {
    if (!send(aseba::list_nodes())) return false;
    if (!wait_for([&](const aseba::Message& m) {
          if (m.type != aseba::kNodePresent) return false;
          node_ = m.source;
          return true;
        }, remaining())) {
      error_ = "no Aseba node answered LIST_NODES at " + config_.host + ":" + std::to_string(config_.port);
      return false;
    }
  }
  // Offsets come from the node's own description, never from a table of ours.
  description_ = {};
  uint16_t next_offset = 0;
  if (!send(aseba::get_node_description(node_))) return false;
  bool malformed = false;
  if (!wait_for([&](const aseba::Message& m) {
        if (m.source != node_) return false;
        if (m.type == aseba::kDescription || m.type == aseba::kNamedVariableDescription ||
            m.type == aseba::kLocalEventDescription) {
          if (!aseba::add_to_description(m, description_, next_offset)) malformed = true;
        }
        return malformed || description_.complete();
      }, remaining()) || malformed) {
    error_ = malformed ? "malformed node description" : "incomplete node description: " + error_;
    return false;
  }
  const auto find = [&](const char* name, uint16_t& offset, uint16_t& size) {
    auto it = description_.variables.find(name);
    if (it == description_.variables.end()) {
      error_ = "node '" + description_.name + "' has no variable " + name + " (not a Thymio II?)";
      return false;
    }
    offset = it->second.first;
    size = it->second.second;
    return true;
  };
  uint16_t size = 0;
  if (!find("prox.horizontal", prox_offset_, prox_size_) || !find("motor.left.target", left_target_, size) ||
      !find("motor.right.target", right_target_, size))
    return false;
  for (int i : config_.prox_indices)
    if (i < 0 || i >= prox_size_) {
      error_ = "prox index " + std::to_string(i) + " out of range: prox.horizontal has " +
               std::to_string(prox_size_) + " values";
      return false;
    }
  // The robot starts still whatever it was doing before the bridge came, and from now on only
  // the failsafe program drives it.
  if (!load_failsafe(remaining())) return false;
  if (!stop()) {
    error_ = "the robot did not confirm its motors stopped after the failsafe program was loaded: " + error_;
    return false;
  }
  return true;
}

bool ThymioDriver::load_failsafe(double timeout_s) {
  loaded_ = false;
  const auto layout = aseba::failsafe_layout(description_, error_);
  if (!layout) return false;
  failsafe_ = *layout;
  ttl_ticks_ = aseba::failsafe_ttl_ticks(config_.heartbeat_timeout_s, config_.failsafe_tick_ms);
  // As Aseba Studio loads a program: bytecode, reset, then our variables zeroed (a previous
  // program's values must not drive the motors), then run.
  if (!send(aseba::set_bytecode(node_, 0, aseba::failsafe_bytecode(failsafe_, config_.failsafe_tick_ms))) ||
      !send(aseba::reset(node_)) ||
      !send(aseba::set_variables(node_, failsafe_.fs_left(), std::vector<int16_t>(aseba::kFailsafeVariables, 0))) ||
      !send(aseba::run(node_)))
    return false;
  // Running once its timer ticks: a few ticks, or the program never started.
  const auto start = Clock::now();
  std::vector<int16_t> v;
  for (;;) {
    const double left = std::max(0.0, timeout_s - std::chrono::duration<double>(Clock::now() - start).count());
    if (!get(failsafe_.fs_ticks(), 1, v, left)) {
      error_ = "no answer while loading the failsafe program: " + error_;
      return false;
    }
    if (v[0] >= 2) break;
    if (left <= 0.05) {
      error_ = "the failsafe program loaded on node " + std::to_string(node_) + " does not run (its timer0 never ticked)";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(config_.failsafe_tick_ms));
  }
  last_ticks_ = v[0];
  ticks_changed_s_ = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  loaded_ = true;
  return true;
}

bool ThymioDriver::drop_queued() {
  link_->scratch.clear();
  while (link_->tcp.receive(link_->scratch, 0.0, error_) > 0) {
  }
  if (!link_->tcp.open() || !error_.empty()) return false;
  link_->splitter.feed(link_->scratch.data(), link_->scratch.size());
  while (link_->splitter.next()) {
  }  // a partial message stays for the framing
  return true;
}

bool ThymioDriver::get(uint16_t start, uint16_t count, std::vector<int16_t>& values, double timeout_s) {
  if (!send(aseba::get_variables(node_, start, count))) return false;
  return wait_for([&](const aseba::Message& m) {
    uint16_t at = 0;
    return m.source == node_ && aseba::parse_variables(m, at, values) && at == start && values.size() == count;
  }, timeout_s);
}

bool ThymioDriver::read(SensorFrame& out, double timeout_s) {
  error_.clear();
  // Drop what is queued: late answers to earlier requests, and behind an asebaswitch the
  // answers to other clients' requests, would otherwise be taken for this one and lag more
  // with every frame.
  if (!drop_queued()) return false;
  // Both requests at once (one round trip: a robot behind a switch answers at its own pace).
  std::vector<int16_t> values, fs;
  if (!send(aseba::get_variables(node_, prox_offset_, prox_size_)) ||
      !send(aseba::get_variables(node_, failsafe_.fs_ticks(), 1)))
    return false;
  bool have_prox = false, have_fs = false;
  if (!wait_for([&](const aseba::Message& m) {
        uint16_t at = 0;
        std::vector<int16_t> v;
        if (m.source != node_ || !aseba::parse_variables(m, at, v)) return false;
        if (at == prox_offset_ && v.size() == prox_size_) {
          values = v;
          have_prox = true;
        } else if (at == failsafe_.fs_ticks() && v.size() == 1) {
          fs = v;
          have_fs = true;
        }
        return have_prox && have_fs;
      }, timeout_s))
    return false;
  // The failsafe must keep ticking: if it stopped, someone loaded another program (or the robot
  // was reset), and our writes would land in that program's variables.
  const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  if (fs[0] != last_ticks_) {
    last_ticks_ = fs[0];
    ticks_changed_s_ = now;
  } else if (now - ticks_changed_s_ > std::max(0.5, 4.0 * config_.failsafe_tick_ms / 1000.0)) {
    error_ = "the failsafe program stopped running on the robot (another program loaded, or the robot reset)";
    loaded_ = false;
    return false;
  }
  out.ir_max_range_m = config_.ir_max_range_m;
  out.ir_ranges_m.resize(config_.prox_indices.size());
  for (std::size_t i = 0; i < config_.prox_indices.size(); ++i)
    out.ir_ranges_m[i] = prox_to_range(config_, values[static_cast<std::size_t>(config_.prox_indices[i])]);
  return true;
}

bool ThymioDriver::write_targets(int left, int right, int ttl) {
  return send(aseba::set_variables(node_, failsafe_.fs_left(),
                                   {static_cast<int16_t>(left), static_cast<int16_t>(right), static_cast<int16_t>(ttl)}));
}

bool ThymioDriver::write(const BodyCommand& c) {
  const auto [left, right] = wheel_targets(config_, c.linear_mps, c.angular_radps);
  error_.clear();
  if (!loaded_) {
    error_ = "the failsafe program is not running: the bridge does not drive this robot";
    return false;
  }
  // Only through the failsafe: the command with a fresh heartbeat (ttl in timer ticks). A stop
  // also goes to the targets at once, not at the program's next tick (zero is always safe).
  if (!write_targets(left, right, ttl_ticks_)) return false;
  if (left == 0 && right == 0)
    return send(aseba::set_variables(node_, left_target_, {0})) && send(aseba::set_variables(node_, right_target_, {0}));
  return true;
}

bool ThymioDriver::stop() {
  if (!link_->tcp.open() || left_target_ == right_target_) return false;
  // The failsafe's command and heartbeat to zero, and the targets zeroed at once rather than at
  // its next tick; then read back until the node says so (a write is not a stop until then).
  const auto deadline = Clock::now() + std::chrono::milliseconds(1000);
  while (Clock::now() < deadline) {
    error_.clear();
    if (loaded_ && !write_targets(0, 0, 0)) return false;
    if (!send(aseba::set_variables(node_, left_target_, {0})) || !send(aseba::set_variables(node_, right_target_, {0})))
      return false;
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    std::vector<int16_t> l, r, fs;
    // A failed read is a lost link or the deadline: either way no confirmation comes.
    if (!drop_queued() || !get(left_target_, 1, l, left) || !get(right_target_, 1, r, left)) return false;
    if (loaded_ && !get(failsafe_.fs_left(), 3, fs, left)) return false;
    if (l[0] == 0 && r[0] == 0 && (!loaded_ || (fs[0] == 0 && fs[1] == 0 && fs[2] == 0))) return true;
  }
  if (error_.empty()) error_ = "the robot's motor targets did not read back as 0 within 1 s";
  return false;
}

void ThymioDriver::disconnect() {
  link_->tcp.close_gracefully(0.3);
  link_->splitter = aseba::Splitter{};
  loaded_ = false;
}

}  // namespace levyswarm::hw_bridge
