// levyswarm-mav-emulator: a MAVLink v2 vehicle (ArduSub-like) in a square tank, for tests and
// demos. Streams HEARTBEAT (1 Hz), ATTITUDE, DISTANCE_SENSOR (10 Hz: forward, right, back, left,
// down) and SERVO_OUTPUT_RAW (10 Hz: its thrusters, 1500 us neutral), obeys MANUAL_CONTROL, and
// answers PARAM_REQUEST_READ for ArduSub's failsafe parameters, which it implements:
// FS_PILOT_INPUT = 2 disarms FS_PILOT_TIMEOUT s after the last MANUAL_CONTROL; FS_GCS_ENABLE =
// 2 disarms, 3 (depth hold) and 4 (surface) stop horizontal motion, FS_GCS_TIMEOUT s after the
// last GCS heartbeat; 0 and 1 (warn only) keep the last command for ever, as a real vehicle
// would. It arms at the first MANUAL_CONTROL (as if the pilot had armed it) and stays disarmed
// after a failsafe. Prints one JSON line of what it received when stopped.

#include <atomic>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <string>

#include <CLI/CLI.hpp>

#include "levyswarm/hw_bridge/mavlink.h"
#include "socket.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string hex(const std::vector<uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (uint8_t c : b) {
    s.push_back(d[c >> 4]);
    s.push_back(d[c & 15]);
  }
  return s;
}

// Distance from (x, y) along heading a to the walls of [0, side]^2.
double ray_to_wall(double x, double y, double a, double side) {
  double best = 1e9;
  const double dx = std::cos(a), dy = std::sin(a);
  if (dx > 1e-9) best = std::min(best, (side - x) / dx);
  if (dx < -1e-9) best = std::min(best, -x / dx);
  if (dy > 1e-9) best = std::min(best, (side - y) / dy);
  if (dy < -1e-9) best = std::min(best, -y / dy);
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace levyswarm::hw_bridge;
  CLI::App app{"levyswarm-mav-emulator: a MAVLink v2 underwater vehicle in a square tank"};
  std::string listen = "127.0.0.1:14555", gcs = "127.0.0.1:14550", dump;
  double side = 10.0, full_forward = 1.0, full_yaw = 1.0;
  int sysid = 1;
  app.add_option("--listen", listen, "HOST:PORT this vehicle receives on")->capture_default_str();
  app.add_option("--gcs", gcs, "HOST:PORT of the ground station (the bridge)")->capture_default_str();
  app.add_option("--tank", side, "side of the square tank, in metres")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  app.add_option("--full-forward", full_forward, "speed at MANUAL_CONTROL x = 1000, m/s")->capture_default_str();
  app.add_option("--full-yaw", full_yaw, "yaw rate at r = 1000, rad/s")->capture_default_str();
  app.add_option("--sysid", sysid, "this vehicle's system id")->check(CLI::Range(1, 255))->capture_default_str();
  app.add_option("--dump", dump, "write every datagram, received (rx) and sent (tx), as hex lines");
  double fs_pilot_input = 2, fs_pilot_timeout = 1.0, fs_gcs_enable = 0, fs_gcs_timeout = 5.0;
  bool no_params = false;
  app.add_option("--fs-pilot-input", fs_pilot_input, "FS_PILOT_INPUT: 0 off, 1 warn only, 2 disarm")
      ->check(CLI::Range(0, 2))->capture_default_str();
  app.add_option("--fs-pilot-timeout", fs_pilot_timeout, "FS_PILOT_TIMEOUT, s")->check(CLI::Range(0.1, 10.0))->capture_default_str();
  app.add_option("--fs-gcs-enable", fs_gcs_enable, "FS_GCS_ENABLE: 0 off, 1 warn, 2 disarm, 3 depth hold, 4 surface")
      ->check(CLI::Range(0, 4))->capture_default_str();
  app.add_option("--fs-gcs-timeout", fs_gcs_timeout, "FS_GCS_TIMEOUT, s")->check(CLI::Range(0.1, 60.0))->capture_default_str();
  app.add_flag("--no-params", no_params, "answer no PARAM_REQUEST_READ (a vehicle whose failsafe cannot be read)");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  auto split = [](const std::string& t, std::string& h, int& p) {
    const auto c = t.rfind(':');
    if (c == std::string::npos) return false;
    h = t.substr(0, c);
    try {
      p = std::stoi(t.substr(c + 1));
    } catch (...) {
      return false;
    }
    return true;
  };
  std::string lh, gh, error;
  int lp = 0, gp = 0;
  sockaddr_in to{};
  internal::UdpSocket udp;
  if (!split(listen, lh, lp) || !split(gcs, gh, gp) || !internal::resolve(gh, gp, to, error) ||
      !udp.bind(lh, lp, error)) {
    std::fprintf(stderr, "levyswarm-mav-emulator: bad address or %s\n", error.c_str());
    return EXIT_FAILURE;
  }
  std::ofstream out;
  if (!dump.empty()) out.open(dump);

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  double x = side / 2, y = side / 2, yaw = 0;  // ENU, yaw counter-clockwise from +x
  double v = 0, w = 0;
  double travelled = 0;
  auto last_manual = Clock::now() - std::chrono::hours(1);
  uint64_t heartbeats = 0, manuals = 0, forward_manuals = 0;
  // Steady-clock time (CLOCK_MONOTONIC, as Python's time.monotonic) of the last MANUAL_CONTROL
  // that moved the vehicle: a test compares it with when it killed something, in s.
  double last_moving_s = -1;
  bool armed = false;
  std::string failsafe = "none";  // which failsafe fired
  double failsafe_s = -1;         // when (steady clock, s)
  uint64_t param_requests = 0;
  auto last_gcs_heartbeat = Clock::now();
  bool gcs_heard = false;
  auto steady_s = [](Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); };
  const std::map<std::string, double> params{{"FS_PILOT_INPUT", fs_pilot_input}, {"FS_PILOT_TIMEOUT", fs_pilot_timeout},
                                             {"FS_GCS_ENABLE", fs_gcs_enable}, {"FS_GCS_TIMEOUT", fs_gcs_timeout}};
  mavlink::ManualControl last{};
  mavlink::Parser parser;
  uint8_t seq = 0;
  auto send = [&](uint32_t id, const std::vector<uint8_t>& p) {
    mavlink::Frame f;
    f.seq = seq++;
    f.sysid = static_cast<uint8_t>(sysid);
    f.compid = 1;
    f.msgid = id;
    f.payload = p;
    const auto bytes = mavlink::encode(f, *mavlink::crc_extra(id));
    udp.send_to(bytes, to, error);
    if (out) out << "tx " << hex(bytes) << "\n";
  };
  auto next_fast = Clock::now(), next_beat = Clock::now();
  auto last_step = Clock::now();
  std::vector<uint8_t> dgram;
  while (!g_stop) {
    const auto now = Clock::now();
    const auto boot_ms = static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(now - t0).count());
    if (now >= next_beat) {
      mavlink::Heartbeat hb;
      hb.type = 12;      // MAV_TYPE_SUBMARINE
      hb.autopilot = 3;  // MAV_AUTOPILOT_ARDUPILOTMEGA
      hb.base_mode = static_cast<uint8_t>((armed ? 128 : 0) | 1);  // armed flag, custom mode
      send(mavlink::kHeartbeatId, mavlink::payload(hb));
      next_beat += std::chrono::seconds(1);
    }
    if (now >= next_fast) {
      const double dt = std::chrono::duration<double>(now - last_step).count();
      last_step = now;
      // The vehicle's own failsafes: silence of the pilot (MANUAL_CONTROL) or of the GCS (heartbeat).
      auto fire = [&](const char* which, bool disarm) {
        v = w = 0;
        if (disarm) armed = false;
        if (failsafe == "none") {
          failsafe = which;
          failsafe_s = steady_s(now);
        }
      };
      if (armed && fs_pilot_input == 2 && now - last_manual > std::chrono::duration<double>(fs_pilot_timeout))
        fire("pilot input", true);
      if (armed && gcs_heard && fs_gcs_enable >= 2 &&
          now - last_gcs_heartbeat > std::chrono::duration<double>(fs_gcs_timeout))
        fire("gcs", fs_gcs_enable == 2);
      const double nx = std::clamp(x + v * std::cos(yaw) * dt, 0.2, side - 0.2);
      const double ny = std::clamp(y + v * std::sin(yaw) * dt, 0.2, side - 0.2);
      travelled += std::hypot(nx - x, ny - y);
      x = nx;
      y = ny;
      yaw = std::remainder(yaw + w * dt, 2 * std::numbers::pi);
      mavlink::Attitude a;
      a.time_boot_ms = boot_ms;
      a.yaw = static_cast<float>(-yaw);  // NED yaw is clockwise
      a.yawspeed = static_cast<float>(-w);
      send(mavlink::kAttitudeId, mavlink::payload(a));
      // Orientation o (yaw 45*o degrees clockwise) looks at yaw - o * pi/4 in ENU.
      for (int o : {0, 2, 4, 6}) {
        mavlink::DistanceSensor d;
        d.time_boot_ms = boot_ms;
        d.min_distance = 10;
        d.max_distance = 500;
        const double r = ray_to_wall(x, y, yaw - o * std::numbers::pi / 4, side);
        d.current_distance = static_cast<uint16_t>(std::lround(std::min(r, 6.0) * 100));  // > max: nothing seen
        d.type = 1;  // MAV_DISTANCE_SENSOR_ULTRASOUND
        d.id = static_cast<uint8_t>(o);
        d.orientation = static_cast<uint8_t>(o);
        send(mavlink::kDistanceSensorId, mavlink::payload(d));
      }
      mavlink::DistanceSensor down;
      down.time_boot_ms = boot_ms;
      down.min_distance = 10;
      down.max_distance = 5000;
      down.current_distance = 200;
      down.id = 25;
      down.orientation = 25;  // MAV_SENSOR_ROTATION_PITCH_270
      send(mavlink::kDistanceSensorId, mavlink::payload(down));
      // Thrusters: 1 and 2 forward and yaw, 3 and 4 vertical, 5 and 6 lateral (unused here).
      mavlink::ServoOutputRaw servo;
      servo.time_usec = boot_ms * 1000u;
      const double fx = full_forward > 0 ? v / full_forward : 0, fr = full_yaw > 0 ? -w / full_yaw : 0;
      auto pwm = [](double u) { return static_cast<uint16_t>(std::lround(1500 + 400 * std::clamp(u, -1.0, 1.0))); };
      servo.servo = {pwm(fx - fr), pwm(fx + fr), 1500, 1500, 1500, 1500, 0, 0};
      send(mavlink::kServoOutputRawId, mavlink::payload(servo));
      next_fast += std::chrono::milliseconds(100);
    }
    sockaddr_in from{};
    const auto wait = std::min(next_fast, next_beat) - Clock::now();
    if (udp.receive(dgram, from, std::max(0.0, std::chrono::duration<double>(wait).count()), error) <= 0) continue;
    if (out) out << "rx " << hex(dgram) << "\n";
    parser.feed_datagram(dgram.data(), dgram.size());
    while (auto f = parser.next()) {
      if (f->msgid == mavlink::kHeartbeatId) {
        ++heartbeats;
        last_gcs_heartbeat = Clock::now();
        gcs_heard = true;
      }
      if (f->msgid == mavlink::kParamRequestReadId) {
        const auto q = mavlink::decode_param_request_read(f->payload);
        ++param_requests;
        auto it = params.find(q.param_id);
        if (no_params || q.target_system != sysid || it == params.end()) continue;
        mavlink::ParamValue pv;
        pv.param_id = it->first;
        pv.param_value = static_cast<float>(it->second);
        pv.param_count = static_cast<uint16_t>(params.size());
        pv.param_index = static_cast<uint16_t>(std::distance(params.begin(), it));
        send(mavlink::kParamValueId, mavlink::payload(pv));
        continue;
      }
      if (f->msgid != mavlink::kManualControlId) continue;
      last = mavlink::decode_manual_control(f->payload);
      if (last.target != sysid) continue;
      ++manuals;
      if (failsafe == "none") armed = true;  // the pilot armed it; a failsafe's disarm stays
      if (!armed) continue;
      if (last.x > 0) ++forward_manuals;
      last_manual = Clock::now();
      if (last.x != 0 || last.r != 0)
        last_moving_s = std::chrono::duration<double>(last_manual.time_since_epoch()).count();
      v = last.x / 1000.0 * full_forward;
      w = -last.r / 1000.0 * full_yaw;
    }
  }
  std::printf("{\"heartbeats\":%llu,\"manual_control\":%llu,\"forward_manual_control\":%llu,"
              "\"bad_crc\":%llu,\"travelled_m\":%.3f,\"last_x\":%d,\"last_r\":%d,\"last_z\":%d,"
              "\"last_moving_s\":%.6f,\"armed\":%s,\"failsafe\":\"%s\",\"failsafe_s\":%.6f,"
              "\"param_requests\":%llu}\n",
              static_cast<unsigned long long>(heartbeats), static_cast<unsigned long long>(manuals),
              static_cast<unsigned long long>(forward_manuals), static_cast<unsigned long long>(parser.bad_crc()),
              travelled, last.x, last.r, last.z, last_moving_s, armed ? "true" : "false", failsafe.c_str(),
              failsafe_s, static_cast<unsigned long long>(param_requests));
  return EXIT_SUCCESS;
}
