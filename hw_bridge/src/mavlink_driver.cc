#include "levyswarm/hw_bridge/mavlink_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <arpa/inet.h>

#include "socket.h"

namespace levyswarm::hw_bridge {

using Clock = std::chrono::steady_clock;

namespace {

int16_t scaled(double value, double full, double lo, double hi) {
  if (!std::isfinite(value) || full <= 0) return 0;
  return static_cast<int16_t>(std::lround(std::clamp(value / full * 1000.0, lo, hi)));
}

}  // namespace

mavlink::ManualControl manual_control_for(const MavlinkConfig& c, const BodyCommand& k) {
  mavlink::ManualControl m;
  m.target = c.target_system;
  m.x = scaled(k.linear_mps, c.full_forward_mps, -1000, 1000);
  m.r = static_cast<int16_t>(-scaled(k.angular_radps, c.full_yaw_radps, -1000, 1000));
  m.z = static_cast<int16_t>(500 + scaled(k.vertical_mps, c.full_vertical_mps, -1000, 1000) / 2);
  m.y = 0;
  return m;
}

namespace {

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%g s", s);
  return b;
}

std::string value(const char* name, const std::optional<double>& v) {
  char b[64];
  if (v) std::snprintf(b, sizeof b, "%s = %g", name, *v);
  else std::snprintf(b, sizeof b, "%s not read", name);
  return b;
}

}  // namespace

std::string failsafe_on_silence(const VehicleFailsafe& f) {
  std::string out;
  if (f.pilot_input && *f.pilot_input == 2)
    out = "FS_PILOT_INPUT = 2: disarms after FS_PILOT_TIMEOUT = " +
          (f.pilot_timeout ? seconds(*f.pilot_timeout) : std::string("? s")) + " without MANUAL_CONTROL";
  if (f.gcs_enable && *f.gcs_enable >= 2 && *f.gcs_enable <= 4) {
    static const char* action[] = {"disarms", "holds its depth (no thrust but for depth)", "surfaces"};
    if (!out.empty()) out += "; ";
    out += "FS_GCS_ENABLE = " + std::to_string(static_cast<int>(*f.gcs_enable)) + ": " +
           action[static_cast<int>(*f.gcs_enable) - 2] + " after " +
           (f.gcs_timeout ? "FS_GCS_TIMEOUT = " + seconds(*f.gcs_timeout) : std::string("its GCS timeout")) +
           " without a GCS heartbeat";
  }
  return out;
}

std::string describe_failsafe_params(const VehicleFailsafe& f) {
  return value("FS_PILOT_INPUT", f.pilot_input) + ", " + value("FS_PILOT_TIMEOUT", f.pilot_timeout) + ", " +
         value("FS_GCS_ENABLE", f.gcs_enable) + ", " + value("FS_GCS_TIMEOUT", f.gcs_timeout);
}

bool thrusters_neutral(const mavlink::ServoOutputRaw& s, int band_us) {
  for (uint16_t v : s.servo)
    if (v != 0 && std::abs(static_cast<int>(v) - 1500) > band_us) return false;
  return true;
}

struct MavlinkDriver::Link {
  internal::UdpSocket udp;
  mavlink::Parser parser;
  sockaddr_in vehicle{};
  bool have_vehicle = false;
  Clock::time_point last_heard{};
  bool heard_any = false;
  struct Range {
    double m;
    Clock::time_point at;
  };
  std::map<int, Range> ranges;  // by orientation
  std::vector<uint8_t> datagram;
  std::map<std::string, double> params;  // PARAM_VALUE by name
  // The last SERVO_OUTPUT_RAW: when it came and whether the thrusters were at neutral.
  std::optional<Clock::time_point> servo_at;
  bool servo_neutral = false;
};

MavlinkDriver::MavlinkDriver(MavlinkConfig config) : config_(std::move(config)), link_(new Link) {}
MavlinkDriver::~MavlinkDriver() = default;

std::string MavlinkDriver::describe() const {
  std::string to = config_.vehicle_host.empty() ? "first sender" : config_.vehicle_host + ":" + std::to_string(config_.vehicle_port);
  std::string fs = on_silence_.empty()
                       ? (config_.require_vehicle_failsafe ? "" : "; WARNING: no vehicle failsafe, it keeps its last command if this bridge dies")
                       : "; its failsafe: " + on_silence_;
  return "MAVLink vehicle " + std::to_string(config_.target_system) + " (udp " + config_.listen_host +
         ":" + std::to_string(config_.listen_port) + ", sending to " + to + fs + ")";
}

bool MavlinkDriver::connect(double timeout_s) {
  disconnect();
  error_.clear();
  refused_ = false;
  if (!link_->udp.bind(config_.listen_host, config_.listen_port, error_)) return false;
  if (!config_.vehicle_host.empty()) {
    if (!internal::resolve(config_.vehicle_host, config_.vehicle_port, link_->vehicle, error_)) return false;
    link_->have_vehicle = true;
  }
  // Connected once the vehicle is heard; our heartbeat goes out meanwhile if we know where to.
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  last_heartbeat_sent_s_ = -1e9;
  while (!link_->heard_any) {
    tick(std::chrono::duration<double>(Clock::now().time_since_epoch()).count());
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) break;
    drain(std::min(left, 0.1));
  }
  if (!link_->heard_any) {
    error_ = "no MAVLink frame from the vehicle on udp port " + std::to_string(config_.listen_port) +
             " within " + std::to_string(timeout_s) + " s";
    return false;
  }
  // Nothing on the vehicle stops it if we go silent: do not drive it (unless told, loudly).
  const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
  read_failsafe(std::max(0.2, std::min(left, config_.param_timeout_s)));
  on_silence_ = failsafe_on_silence(failsafe_);
  if (on_silence_.empty() && config_.require_vehicle_failsafe) {
    refused_ = true;
    error_ = "refusing to drive MAVLink vehicle " + std::to_string(config_.target_system) +
             ": no failsafe of its own would stop it if this bridge, its host or the link died (" +
             describe_failsafe_params(failsafe_) +
             "); set FS_PILOT_INPUT = 2 or FS_GCS_ENABLE = 2..4 on the vehicle, or pass --allow-no-vehicle-failsafe";
    return false;
  }
  if (!stop()) error_.clear();  // no acknowledgement yet is no reason not to connect
  return true;
}

bool MavlinkDriver::read_failsafe(double timeout_s) {
  failsafe_ = {};
  link_->params.clear();
  static const char* names[] = {"FS_PILOT_INPUT", "FS_PILOT_TIMEOUT", "FS_GCS_ENABLE", "FS_GCS_TIMEOUT"};
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  // UDP: ask again for what has not come, a few times within the timeout.
  while (Clock::now() < deadline) {
    bool all = true;
    for (const char* n : names) {
      if (link_->params.count(n)) continue;
      all = false;
      mavlink::ParamRequestRead r;
      r.target_system = config_.target_system;
      r.target_component = config_.target_component;
      r.param_id = n;
      send(mavlink::kParamRequestReadId, mavlink::payload(r));
    }
    if (all) break;
    const auto until = std::min(deadline, Clock::now() + std::chrono::milliseconds(300));
    while (Clock::now() < until) drain(std::chrono::duration<double>(until - Clock::now()).count());
  }
  auto get = [&](const char* n) -> std::optional<double> {
    auto it = link_->params.find(n);
    return it == link_->params.end() ? std::nullopt : std::optional<double>(it->second);
  };
  failsafe_.pilot_input = get("FS_PILOT_INPUT");
  failsafe_.pilot_timeout = get("FS_PILOT_TIMEOUT");
  failsafe_.gcs_enable = get("FS_GCS_ENABLE");
  failsafe_.gcs_timeout = get("FS_GCS_TIMEOUT");
  return failsafe_.pilot_input || failsafe_.gcs_enable;
}

void MavlinkDriver::drain(double timeout_s) {
  sockaddr_in from{};
  double wait = timeout_s;
  for (;;) {
    const int r = link_->udp.receive(link_->datagram, from, wait, error_);
    if (r <= 0) return;
    wait = 0;  // the first datagram may be waited for; the rest only if already there
    link_->parser.feed_datagram(link_->datagram.data(), link_->datagram.size());
    bool from_vehicle = false;
    while (auto f = link_->parser.next()) {
      if (f->sysid != config_.target_system) continue;
      from_vehicle = true;
      const auto now = Clock::now();
      if (f->msgid == mavlink::kAttitudeId) {
        attitude_ = mavlink::decode_attitude(f->payload);
      } else if (f->msgid == mavlink::kParamValueId) {
        const auto v = mavlink::decode_param_value(f->payload);
        link_->params[v.param_id] = v.param_value;
      } else if (f->msgid == mavlink::kServoOutputRawId) {
        link_->servo_at = now;
        link_->servo_neutral = thrusters_neutral(mavlink::decode_servo_output_raw(f->payload), config_.neutral_band_us);
      } else if (f->msgid == mavlink::kDistanceSensorId) {
        const auto d = mavlink::decode_distance_sensor(f->payload);
        // Out of the sensor's own bounds means nothing seen (ArduPilot's convention).
        const bool seen = d.current_distance >= d.min_distance && d.current_distance <= d.max_distance &&
                          d.max_distance > 0;
        link_->ranges[d.orientation] = {seen ? d.current_distance / 100.0 : config_.ir_max_range_m, now};
      }
    }
    if (from_vehicle) {
      link_->last_heard = Clock::now();
      link_->heard_any = true;
      if (!link_->have_vehicle) {
        link_->vehicle = from;
        link_->have_vehicle = true;
      }
    }
  }
}

bool MavlinkDriver::read(SensorFrame& out, double timeout_s) {
  error_.clear();
  drain(std::min(timeout_s, 0.005));
  const auto now = Clock::now();
  if (!link_->heard_any ||
      now - link_->last_heard > std::chrono::duration<double>(config_.link_timeout_s)) {
    error_ = "no MAVLink frame from the vehicle for " + std::to_string(config_.link_timeout_s) + " s";
    return false;
  }
  const bool level = std::abs(attitude_.roll) <= config_.max_tilt_rad && std::abs(attitude_.pitch) <= config_.max_tilt_rad;
  out.ir_max_range_m = config_.ir_max_range_m;
  out.ir_ranges_m.assign(config_.orientations.size(), config_.ir_max_range_m);
  auto fresh = [&](int orientation, double& into) {
    auto it = link_->ranges.find(orientation);
    if (it == link_->ranges.end() || now - it->second.at > std::chrono::duration<double>(config_.reading_timeout_s))
      return false;
    into = it->second.m;
    return true;
  };
  for (std::size_t i = 0; i < config_.orientations.size(); ++i) {
    double r = 0;
    // A tilted vehicle's horizontal sensor sees the floor or the surface, not an obstacle.
    if (level && fresh(config_.orientations[i], r)) out.ir_ranges_m[i] = std::min(r, config_.ir_max_range_m);
  }
  double r = 0;
  out.clearance_below_m = fresh(25, r) ? r : 1e9;  // MAV_SENSOR_ROTATION_PITCH_270: down
  out.clearance_above_m = fresh(24, r) ? r : 1e9;  // MAV_SENSOR_ROTATION_PITCH_90: up
  return true;
}

bool MavlinkDriver::send(uint32_t msgid, const std::vector<uint8_t>& p) {
  if (!link_->have_vehicle) return true;  // nobody to send to yet
  mavlink::Frame f;
  f.seq = seq_++;
  f.sysid = config_.sysid;
  f.compid = config_.compid;
  f.msgid = msgid;
  f.payload = p;
  return link_->udp.send_to(mavlink::encode(f, *mavlink::crc_extra(msgid)), link_->vehicle, error_);
}

void MavlinkDriver::tick(double now_s) {
  if (now_s - last_heartbeat_sent_s_ >= 1.0) {
    if (send(mavlink::kHeartbeatId, mavlink::payload(mavlink::Heartbeat{}))) last_heartbeat_sent_s_ = now_s;
  }
}

bool MavlinkDriver::write(const BodyCommand& c) {
  error_.clear();
  return send(mavlink::kManualControlId, mavlink::payload(manual_control_for(config_, c)));
}

bool MavlinkDriver::stop() {
  // MANUAL_CONTROL has no acknowledgement, and a datagram may be lost: send the stop until the
  // vehicle's own report of its thrusters (SERVO_OUTPUT_RAW, sent after our stop) says neutral.
  const auto sent = Clock::now();
  const auto deadline = sent + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.stop_ack_timeout_s));
  auto next_send = sent;
  while (Clock::now() < deadline) {
    if (Clock::now() >= next_send) {
      if (!write(BodyCommand{})) return false;
      next_send = Clock::now() + std::chrono::milliseconds(100);
    }
    drain(0.02);
    if (link_->servo_at && *link_->servo_at > sent + std::chrono::milliseconds(20) && link_->servo_neutral) return true;
  }
  error_ = "the vehicle did not report neutral thrusters (SERVO_OUTPUT_RAW) within " +
           seconds(config_.stop_ack_timeout_s) + " of the stop";
  return false;
}

void MavlinkDriver::disconnect() {
  link_->udp.close();
  link_->parser = mavlink::Parser{};
  link_->have_vehicle = false;
  link_->heard_any = false;
  link_->ranges.clear();
  link_->servo_at.reset();
}

}  // namespace levyswarm::hw_bridge
