#pragma once
// A MAVLink v2 vehicle over UDP, ArduSub / BlueROV2 style: the bridge is the ground station. It
// sends HEARTBEAT at 1 Hz and MANUAL_CONTROL from the command, and reads DISTANCE_SENSOR (one
// per orientation) and ATTITUDE into the sensor frame.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "levyswarm/hw_bridge/driver.h"
#include "levyswarm/hw_bridge/mavlink.h"

namespace levyswarm::hw_bridge {

struct MavlinkConfig {
  std::string listen_host = "0.0.0.0";
  int listen_port = 14550;          ///< where the vehicle sends (ArduSub's default GCS port)
  /// Where to send; empty: the address the vehicle's first frame came from.
  std::string vehicle_host;
  int vehicle_port = 0;
  uint8_t sysid = 255;              ///< the bridge's system id (a GCS)
  uint8_t compid = 190;             ///< MAV_COMP_ID_MISSIONPLANNER
  uint8_t target_system = 1;        ///< the vehicle's system id
  /// MAV_SENSOR_ORIENTATION of the distance sensor for each range the bus carries, in the
  /// scenario's sensor order (0 forward, 2 right (yaw 90), 4 back, 6 left (yaw 270)).
  std::vector<int> orientations{0, 6, 4, 2};
  double ir_max_range_m = 5.0;      ///< range reported when a sensor sees nothing, in metres
  double reading_timeout_s = 1.0;   ///< a distance older than this is "nothing seen", in s
  double link_timeout_s = 3.0;      ///< no frame from the vehicle for this long: link lost, in s
  double max_tilt_rad = 0.35;       ///< horizontal ranges are ignored beyond this roll/pitch, rad
  double full_forward_mps = 1.0;    ///< speed of MANUAL_CONTROL x = 1000, in m/s
  double full_yaw_radps = 1.0;      ///< yaw rate of r = 1000, in rad/s
  double full_vertical_mps = 0.5;   ///< heave of z = 1000 (0 = full down, 500 neutral), in m/s
  uint8_t target_component = 1;     ///< the vehicle's autopilot (parameters), MAV_COMP_ID_AUTOPILOT1
  /// Refuse to drive a vehicle whose own failsafe would not stop it on silence (read at connect:
  /// FS_PILOT_INPUT / FS_PILOT_TIMEOUT, FS_GCS_ENABLE / FS_GCS_TIMEOUT). false: drive anyway,
  /// with a warning at every connect (levyswarm-bridge --allow-no-vehicle-failsafe).
  bool require_vehicle_failsafe = true;
  double param_timeout_s = 1.5;     ///< for the failsafe parameters at connect, in s
  /// A stop is acknowledged by a SERVO_OUTPUT_RAW with every used output within this of 1500 us.
  int neutral_band_us = 25;
  double stop_ack_timeout_s = 1.0;  ///< how long a stop waits for that, in s
};

/// The vehicle's failsafe parameters as read at connect (absent: not read).
struct VehicleFailsafe {
  std::optional<double> pilot_input;    ///< FS_PILOT_INPUT: 0 off, 1 warn only, 2 disarm
  std::optional<double> pilot_timeout;  ///< FS_PILOT_TIMEOUT, s without MANUAL_CONTROL
  std::optional<double> gcs_enable;     ///< FS_GCS_ENABLE: 0 off, 1 warn, 2 disarm, 3 depth hold, 4 surface
  std::optional<double> gcs_timeout;    ///< FS_GCS_TIMEOUT, s without a GCS heartbeat (ArduSub 4.1+)
};

/// What stops the vehicle when the bridge falls silent, e.g. "FS_PILOT_INPUT = 2: disarms
/// after FS_PILOT_TIMEOUT = 1 s without MANUAL_CONTROL"; empty when nothing would (pure).
std::string failsafe_on_silence(const VehicleFailsafe& f);
/// The parameters as read, for the refusal line, e.g. "FS_PILOT_INPUT = 0, FS_GCS_ENABLE = 1".
std::string describe_failsafe_params(const VehicleFailsafe& f);
/// True when every output in use (non-zero) is within band_us of 1500 us (pure).
bool thrusters_neutral(const mavlink::ServoOutputRaw& s, int band_us);

/// MANUAL_CONTROL for a command (pure; exposed for tests). ENU yaw (counter-clockwise) becomes
/// MAVLink's clockwise r.
mavlink::ManualControl manual_control_for(const MavlinkConfig& c, const BodyCommand& command);

class MavlinkDriver : public Driver {
 public:
  explicit MavlinkDriver(MavlinkConfig config);
  ~MavlinkDriver() override;
  bool connect(double timeout_s) override;
  bool read(SensorFrame& out, double timeout_s) override;
  bool write(const BodyCommand& command) override;
  bool stop() override;
  bool refused() const override { return refused_; }
  void disconnect() override;
  void tick(double now_s) override;
  std::string last_error() const override { return error_; }
  std::string describe() const override;

  /// The last attitude heard (for logs and tests).
  const mavlink::Attitude& attitude() const { return attitude_; }
  /// The failsafe parameters read at the last connect.
  const VehicleFailsafe& vehicle_failsafe() const { return failsafe_; }

 private:
  struct Link;
  void drain(double timeout_s);
  bool send(uint32_t msgid, const std::vector<uint8_t>& payload);
  bool read_failsafe(double timeout_s);

  MavlinkConfig config_;
  std::unique_ptr<Link> link_;
  mavlink::Attitude attitude_;
  VehicleFailsafe failsafe_;
  std::string on_silence_;  // failsafe_on_silence() at the last connect
  bool refused_ = false;
  std::string error_;
  double last_heartbeat_sent_s_ = -1e9;
  uint8_t seq_ = 0;
};

}  // namespace levyswarm::hw_bridge
