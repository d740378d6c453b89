#include "bridge_config.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "levyswarm/config/yaml_section.h"

namespace levyswarm::bridge_node {

using config::internal::closed;
using config::internal::non_negative;
using config::internal::positive;
using config::internal::Range;
using config::internal::Section;

void split_host_port(const std::string& text, std::string& host, int& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("expected HOST:PORT, got '" + text + "'");
  host = text.substr(0, colon);
  try {
    std::size_t used = 0;
    port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1 || port < 0 || port > 65535) throw std::out_of_range("port");
  } catch (const std::exception&) {
    throw std::invalid_argument("bad port in '" + text + "' (0-65535)");
  }
}

namespace {

std::vector<int> read_ints(Section& s, std::string_view key, std::vector<int> current, double lo, double hi) {
  std::vector<double> v(current.begin(), current.end());
  s.read(key, v, closed(lo, hi));
  std::vector<int> out;
  for (double d : v) {
    if (d != static_cast<int>(d)) s.fail(key, "expected integers");
    out.push_back(static_cast<int>(d));
  }
  if (out.empty()) s.fail(key, "expected a non-empty list");
  return out;
}

void read_address(Section& s, std::string_view key, std::string& host, int& port) {
  if (!s.has(key)) return;
  std::string text;
  YAML::Node n = s.raw(key);
  if (!n.IsScalar()) s.fail(key, "expected HOST:PORT");
  text = n.as<std::string>();
  try {
    split_host_port(text, host, port);
  } catch (const std::invalid_argument& e) {
    s.fail(key, e.what());
  }
}

void read_thymio(Section s, hw_bridge::ThymioConfig& t) {
  read_address(s, "address", t.host, t.port);
  s.read("node_id", t.node_id, closed(-1, 65534));
  t.prox_indices = read_ints(s, "prox_indices", t.prox_indices, 0, 64);
  if (s.has("calibration")) {
    YAML::Node list = s.raw("calibration");
    if (!list.IsSequence() || list.size() == 0) s.fail("calibration", "expected a list of [raw, range_m] pairs");
    t.calibration.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node& p = list[i];
      double raw = 0, range = 0;
      try {
        if (!p.IsSequence() || p.size() != 2) throw YAML::Exception(YAML::Mark(), "");
        raw = p[0].as<double>();
        range = p[1].as<double>();
      } catch (const YAML::Exception&) {
        s.fail("calibration", "item " + std::to_string(i) + ": expected [raw, range_m]");
      }
      if (!(range >= 0) || !std::isfinite(raw))
        s.fail("calibration", "item " + std::to_string(i) + ": range_m must be >= 0");
      if (!t.calibration.empty() && raw <= t.calibration.back().first)
        s.fail("calibration", "raw values must increase");
      t.calibration.emplace_back(raw, range);
    }
  }
  s.read("ir_max_range_m", t.ir_max_range_m, positive());
  s.read("units_per_mps", t.units_per_mps, positive());
  s.read("units_per_radps", t.units_per_radps, positive());
  s.read("max_target", t.max_target, closed(1, 32767));
  s.read("failsafe_tick_ms", t.failsafe_tick_ms,
         closed(hw_bridge::aseba::kFailsafeMinTickMs, hw_bridge::aseba::kFailsafeMaxTickMs));
  s.read("heartbeat_timeout_s", t.heartbeat_timeout_s, closed(0.02, 10));
  // The failsafe must last at least two of its ticks, or it stops the robot between two writes.
  if (t.heartbeat_timeout_s < 2.0 * t.failsafe_tick_ms / 1000.0)
    s.fail("heartbeat_timeout_s", "must be at least two failsafe ticks (failsafe_tick_ms = " +
                                      std::to_string(t.failsafe_tick_ms) + ")");
  s.finish();
}

void read_mavlink(Section s, hw_bridge::MavlinkConfig& m) {
  read_address(s, "listen", m.listen_host, m.listen_port);
  read_address(s, "vehicle", m.vehicle_host, m.vehicle_port);
  int v = m.sysid;
  s.read("sysid", v, closed(1, 255));
  m.sysid = static_cast<uint8_t>(v);
  v = m.compid;
  s.read("compid", v, closed(0, 255));
  m.compid = static_cast<uint8_t>(v);
  v = m.target_system;
  s.read("target_system", v, closed(1, 255));
  m.target_system = static_cast<uint8_t>(v);
  m.orientations = read_ints(s, "orientations", m.orientations, 0, 255);
  s.read("ir_max_range_m", m.ir_max_range_m, positive());
  s.read("reading_timeout_s", m.reading_timeout_s, positive());
  s.read("link_timeout_s", m.link_timeout_s, positive());
  s.read("max_tilt_rad", m.max_tilt_rad, closed(0, 3.2));
  s.read("full_forward_mps", m.full_forward_mps, positive());
  s.read("full_yaw_radps", m.full_yaw_radps, positive());
  s.read("full_vertical_mps", m.full_vertical_mps, positive());
  v = m.target_component;
  s.read("target_component", v, closed(0, 255));
  m.target_component = static_cast<uint8_t>(v);
  s.read("require_vehicle_failsafe", m.require_vehicle_failsafe);
  s.read("param_timeout_s", m.param_timeout_s, closed(0.1, 30));
  s.read("neutral_band_us", m.neutral_band_us, closed(0, 500));
  s.read("stop_ack_timeout_s", m.stop_ack_timeout_s, closed(0.05, 10));
  s.finish();
}

}  // namespace

BridgeConfig load_bridge_config(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw config::ConfigError(file + ": " + e.what());
  }
  auto name = std::make_shared<const std::string>(file);
  Section top(root, name, "");
  BridgeConfig c;
  if (top.has("description")) top.raw("description");
  top.read("driver", c.driver, {"thymio", "mavlink"});
  Section loop = top.child("loop");
  loop.read("rate_hz", c.loop.rate_hz, closed(0.5, 1000));
  loop.read("command_timeout_s", c.loop.command_timeout_s, closed(0.01, 60));
  loop.read("world_timeout_s", c.loop.world_timeout_s, closed(0.01, 60));
  loop.read("max_linear_mps", c.loop.max_linear_mps, non_negative());
  loop.read("max_angular_radps", c.loop.max_angular_radps, non_negative());
  loop.read("max_vertical_mps", c.loop.max_vertical_mps, non_negative());
  loop.read("connect_timeout_s", c.connect_timeout_s, closed(0.01, 60));
  loop.read("retry_period_s", c.retry_period_s, closed(0.01, 60));
  loop.read("robot_timeout_s", c.robot_timeout_s, closed(0.01, 60));
  loop.finish();
  read_thymio(top.child("thymio"), c.thymio);
  // The bridge refreshes the heartbeat once per frame: the robot must not stop between two.
  if (c.driver == "thymio" && c.thymio.heartbeat_timeout_s <= c.loop.period_s())
    top.child("thymio").fail("heartbeat_timeout_s", "must be longer than one frame (1 / loop.rate_hz = " +
                                                        std::to_string(c.loop.period_s()) + " s)");
  read_mavlink(top.child("mavlink"), c.mavlink);
  top.finish();
  return c;
}

}  // namespace levyswarm::bridge_node
