#pragma once
// MAVLink v2 framing and the four messages the underwater driver uses, from the MAVLink
// common.xml / minimal.xml definitions (field order on the wire: by type size, extensions last).
// Pure: no sockets here.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace levyswarm::hw_bridge::mavlink {

inline constexpr uint8_t kStxV2 = 0xFD;

// Message ids and CRC_EXTRA seeds (the checksum of each message's definition).
inline constexpr uint32_t kHeartbeatId = 0;
inline constexpr uint8_t kHeartbeatCrcExtra = 50;
inline constexpr uint32_t kParamRequestReadId = 20;
inline constexpr uint8_t kParamRequestReadCrcExtra = 214;
inline constexpr uint32_t kParamValueId = 22;
inline constexpr uint8_t kParamValueCrcExtra = 220;
inline constexpr uint32_t kAttitudeId = 30;
inline constexpr uint32_t kServoOutputRawId = 36;
inline constexpr uint8_t kServoOutputRawCrcExtra = 222;
inline constexpr uint8_t kAttitudeCrcExtra = 39;
inline constexpr uint32_t kManualControlId = 69;
inline constexpr uint8_t kManualControlCrcExtra = 243;
inline constexpr uint32_t kDistanceSensorId = 132;
inline constexpr uint8_t kDistanceSensorCrcExtra = 85;

/// CRC_EXTRA of a known message id, if the driver knows it.
std::optional<uint8_t> crc_extra(uint32_t msgid);

/// CRC-16/MCRF4XX (X.25) as MAVLink uses it, continuing from crc.
uint16_t crc_accumulate(const uint8_t* data, std::size_t n, uint16_t crc = 0xFFFF);

struct Frame {
  uint8_t seq = 0;
  uint8_t sysid = 0;
  uint8_t compid = 0;
  uint32_t msgid = 0;
  std::vector<uint8_t> payload;  ///< as received (v2 drops trailing zero bytes)
};

/// A v2 frame (unsigned); trailing zero bytes of the payload dropped as v2 requires.
std::vector<uint8_t> encode(const Frame& f, uint8_t crc_extra);

/// Splits datagrams or a byte stream into checked v2 frames; a start byte whose frame has a bad
/// checksum or an unknown message id is counted and skipped. v1 frames (0xFE) are skipped.
class Parser {
 public:
  /// Bytes of a stream (serial, TCP): a frame may span feeds.
  void feed(const uint8_t* data, std::size_t n);
  /// One UDP datagram: whole frames only; what is left of the previous one is dropped.
  void feed_datagram(const uint8_t* data, std::size_t n);
  std::optional<Frame> next();
  uint64_t bad_crc() const { return bad_crc_; }
  uint64_t unknown() const { return unknown_; }

 private:
  std::vector<uint8_t> buffer_;
  bool whole_ = false;
  uint64_t bad_crc_ = 0, unknown_ = 0;
};

struct Heartbeat {
  uint32_t custom_mode = 0;
  uint8_t type = 6;            ///< MAV_TYPE_GCS
  uint8_t autopilot = 8;       ///< MAV_AUTOPILOT_INVALID
  uint8_t base_mode = 0;
  uint8_t system_status = 4;   ///< MAV_STATE_ACTIVE
  uint8_t mavlink_version = 3;
};

struct ManualControl {
  int16_t x = 0;  ///< forward, -1000..1000
  int16_t y = 0;  ///< lateral (right), -1000..1000
  int16_t z = 500;  ///< thrust; ArduSub: 0..1000, 500 neutral
  int16_t r = 0;  ///< yaw, clockwise positive, -1000..1000
  uint16_t buttons = 0;
  uint8_t target = 1;  ///< target system id
};

struct Attitude {
  uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0;                ///< rad (NED body frame, yaw clockwise)
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0; ///< rad/s
};

struct DistanceSensor {
  uint32_t time_boot_ms = 0;
  uint16_t min_distance = 0;      ///< cm
  uint16_t max_distance = 0;      ///< cm
  uint16_t current_distance = 0;  ///< cm
  uint8_t type = 0;
  uint8_t id = 0;
  uint8_t orientation = 0;        ///< MAV_SENSOR_ORIENTATION: 0 forward, 1..7 yaw 45..315, 25 down, 24 up
  uint8_t covariance = 0;
};

/// A parameter read by name (param_index -1) or by index.
struct ParamRequestRead {
  int16_t param_index = -1;
  uint8_t target_system = 1;
  uint8_t target_component = 1;  ///< MAV_COMP_ID_AUTOPILOT1
  std::string param_id;          ///< up to 16 characters, not NUL-terminated at 16
};

struct ParamValue {
  float param_value = 0;
  uint16_t param_count = 0;
  uint16_t param_index = 0;
  std::string param_id;
  uint8_t param_type = 9;  ///< MAV_PARAM_TYPE_REAL32
};

/// The vehicle's actuator outputs (PWM in microseconds; 0 unused): its thrusters at neutral
/// (1500 on ArduSub) are the vehicle's own word that it stopped.
struct ServoOutputRaw {
  uint32_t time_usec = 0;
  std::array<uint16_t, 8> servo{};  ///< servo1_raw..servo8_raw, us
  uint8_t port = 0;
};

std::vector<uint8_t> payload(const Heartbeat& m);
std::vector<uint8_t> payload(const ParamRequestRead& m);
std::vector<uint8_t> payload(const ParamValue& m);
std::vector<uint8_t> payload(const ServoOutputRaw& m);
std::vector<uint8_t> payload(const ManualControl& m);
std::vector<uint8_t> payload(const Attitude& m);
std::vector<uint8_t> payload(const DistanceSensor& m);

/// Decoders; a v2 payload shorter than the message is zero-extended first.
Heartbeat decode_heartbeat(const std::vector<uint8_t>& p);
ManualControl decode_manual_control(const std::vector<uint8_t>& p);
Attitude decode_attitude(const std::vector<uint8_t>& p);
DistanceSensor decode_distance_sensor(const std::vector<uint8_t>& p);
ParamRequestRead decode_param_request_read(const std::vector<uint8_t>& p);
ParamValue decode_param_value(const std::vector<uint8_t>& p);
ServoOutputRaw decode_servo_output_raw(const std::vector<uint8_t>& p);

}  // namespace levyswarm::hw_bridge::mavlink
