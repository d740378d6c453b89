#include "levyswarm/hw_bridge/mavlink.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "levyswarm/hw_bridge/mavlink_driver.h"

namespace levyswarm::hw_bridge::mavlink {
namespace {

TEST(Mavlink, ChecksumIsX25) {
  const std::string check = "123456789";
  // CRC-16/MCRF4XX check value of the catalogue of parametrised CRCs.
  EXPECT_EQ(crc_accumulate(reinterpret_cast<const uint8_t*>(check.data()), check.size()), 0x6F91);
}

// CRC_EXTRA as the MAVLink generator derives it from a message's XML definition: the name, then
// each non-extension field's type and name in wire order (stable-sorted by type size).
uint8_t derive_crc_extra(const std::string& name, std::vector<std::pair<std::string, std::string>> fields) {
  auto size_of = [](const std::string& t) {
    if (t == "uint64_t" || t == "int64_t" || t == "double") return 8;
    if (t == "uint32_t" || t == "int32_t" || t == "float") return 4;
    if (t.rfind("uint16_t", 0) == 0 || t.rfind("int16_t", 0) == 0) return 2;
    return 1;
  };
  std::stable_sort(fields.begin(), fields.end(),
                   [&](const auto& a, const auto& b) { return size_of(a.first) > size_of(b.first); });
  std::string text = name + " ";
  for (const auto& [type, field] : fields) {
    // An array ("char[16]") adds its element type, then the name, then its length as one byte.
    const auto bracket = type.find('[');
    text += type.substr(0, bracket) + " " + field + " ";
    if (bracket != std::string::npos) text.push_back(static_cast<char>(std::stoi(type.substr(bracket + 1))));
  }
  const uint16_t crc = crc_accumulate(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  return static_cast<uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

TEST(Mavlink, CrcExtraMatchesTheMessageDefinitions) {
  // Fields in the order of minimal.xml / common.xml; extensions left out, as the generator does.
  EXPECT_EQ(derive_crc_extra("HEARTBEAT", {{"uint8_t", "type"}, {"uint8_t", "autopilot"},
                                           {"uint8_t", "base_mode"}, {"uint32_t", "custom_mode"},
                                           {"uint8_t", "system_status"}, {"uint8_t", "mavlink_version"}}),
            kHeartbeatCrcExtra);
  EXPECT_EQ(derive_crc_extra("ATTITUDE", {{"uint32_t", "time_boot_ms"}, {"float", "roll"}, {"float", "pitch"},
                                          {"float", "yaw"}, {"float", "rollspeed"}, {"float", "pitchspeed"},
                                          {"float", "yawspeed"}}),
            kAttitudeCrcExtra);
  EXPECT_EQ(derive_crc_extra("MANUAL_CONTROL", {{"uint8_t", "target"}, {"int16_t", "x"}, {"int16_t", "y"},
                                                {"int16_t", "z"}, {"int16_t", "r"}, {"uint16_t", "buttons"}}),
            kManualControlCrcExtra);
  EXPECT_EQ(derive_crc_extra("DISTANCE_SENSOR",
                             {{"uint32_t", "time_boot_ms"}, {"uint16_t", "min_distance"},
                              {"uint16_t", "max_distance"}, {"uint16_t", "current_distance"},
                              {"uint8_t", "type"}, {"uint8_t", "id"}, {"uint8_t", "orientation"},
                              {"uint8_t", "covariance"}}),
            kDistanceSensorCrcExtra);
  EXPECT_EQ(derive_crc_extra("PARAM_REQUEST_READ", {{"uint8_t", "target_system"}, {"uint8_t", "target_component"},
                                                    {"char[16]", "param_id"}, {"int16_t", "param_index"}}),
            kParamRequestReadCrcExtra);
  EXPECT_EQ(derive_crc_extra("PARAM_VALUE", {{"char[16]", "param_id"}, {"float", "param_value"},
                                             {"uint8_t", "param_type"}, {"uint16_t", "param_count"},
                                             {"uint16_t", "param_index"}}),
            kParamValueCrcExtra);
  EXPECT_EQ(derive_crc_extra("SERVO_OUTPUT_RAW",
                             {{"uint32_t", "time_usec"}, {"uint8_t", "port"}, {"uint16_t", "servo1_raw"},
                              {"uint16_t", "servo2_raw"}, {"uint16_t", "servo3_raw"}, {"uint16_t", "servo4_raw"},
                              {"uint16_t", "servo5_raw"}, {"uint16_t", "servo6_raw"}, {"uint16_t", "servo7_raw"},
                              {"uint16_t", "servo8_raw"}}),
            kServoOutputRawCrcExtra);
}

TEST(Mavlink, ParametersAndServoOutputsRoundTrip) {
  ParamRequestRead q;
  q.target_system = 3;
  q.param_id = "FS_PILOT_TIMEOUT";  // all 16 characters: no terminator
  const auto q2 = decode_param_request_read(payload(q));
  EXPECT_EQ(q2.param_id, "FS_PILOT_TIMEOUT");
  EXPECT_EQ(q2.param_index, -1);
  EXPECT_EQ(q2.target_system, 3);
  ParamValue v;
  v.param_id = "FS_GCS_ENABLE";
  v.param_value = 2.5f;
  v.param_index = 7;
  const auto v2 = decode_param_value(payload(v));
  EXPECT_EQ(v2.param_id, "FS_GCS_ENABLE");
  EXPECT_FLOAT_EQ(v2.param_value, 2.5f);
  EXPECT_EQ(v2.param_index, 7);
  ServoOutputRaw s;
  s.servo = {1500, 1520, 0, 1480, 0, 0, 0, 0};
  const auto s2 = decode_servo_output_raw(payload(s));
  EXPECT_EQ(s2.servo, s.servo);
  EXPECT_EQ(payload(s).size(), 21u);
}

TEST(Mavlink, FramesRoundTripWithTruncatedPayloads) {
  ManualControl m;
  m.x = 250;
  m.r = -100;
  m.z = 500;
  m.buttons = 0;
  m.target = 0;  // trailing zeros: v2 drops them on the wire
  Frame f;
  f.seq = 7;
  f.sysid = 255;
  f.compid = 190;
  f.msgid = kManualControlId;
  f.payload = payload(m);
  ASSERT_EQ(f.payload.size(), 11u);
  const auto bytes = encode(f, kManualControlCrcExtra);
  EXPECT_EQ(bytes[0], kStxV2);
  EXPECT_EQ(bytes[1], 8u);  // x, y, z, r kept; buttons and target were zero
  // Garbage first, including a false start byte whose "frame" would run past the datagram.
  std::vector<uint8_t> datagram{0x00, 0xFD, 0x01, 0x01};
  datagram.insert(datagram.end(), bytes.begin(), bytes.end());
  Parser dut;
  dut.feed_datagram(datagram.data(), datagram.size());
  auto got = dut.next();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->seq, 7);
  EXPECT_EQ(got->sysid, 255);
  EXPECT_EQ(got->msgid, kManualControlId);
  const ManualControl back = decode_manual_control(got->payload);
  EXPECT_EQ(back.x, 250);
  EXPECT_EQ(back.r, -100);
  EXPECT_EQ(back.z, 500);
  EXPECT_EQ(back.target, 0);
  EXPECT_FALSE(dut.next());

  // On a stream the same garbage only delays the frame until enough bytes follow.
  Parser stream;
  stream.feed(datagram.data(), datagram.size());
  EXPECT_FALSE(stream.next());
  stream.feed(bytes.data(), bytes.size());
  auto first = stream.next();
  auto second = stream.next();
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->seq, 7);
  EXPECT_EQ(second->seq, 7);
}

TEST(Mavlink, BadChecksumsAndUnknownIdsAreCountedAndDropped) {
  Frame f;
  f.sysid = 1;
  f.msgid = kHeartbeatId;
  f.payload = payload(Heartbeat{});
  auto bytes = encode(f, kHeartbeatCrcExtra);
  auto broken = bytes;
  broken[12] ^= 0x40;
  Frame unknown = f;
  unknown.msgid = 12345;
  auto other = encode(unknown, 0);
  Parser dut;
  dut.feed(broken.data(), broken.size());
  dut.feed(other.data(), other.size());
  dut.feed(bytes.data(), bytes.size());
  auto got = dut.next();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->msgid, kHeartbeatId);
  EXPECT_EQ(decode_heartbeat(got->payload).mavlink_version, 3);
  EXPECT_FALSE(dut.next());
  EXPECT_GE(dut.bad_crc(), 1u);
  EXPECT_EQ(dut.unknown(), 1u);
}

TEST(Mavlink, DistanceAndAttitudeDecode) {
  DistanceSensor d;
  d.time_boot_ms = 1234;
  d.min_distance = 10;
  d.max_distance = 500;
  d.current_distance = 321;
  d.orientation = 6;
  const DistanceSensor back = decode_distance_sensor(payload(d));
  EXPECT_EQ(back.current_distance, 321);
  EXPECT_EQ(back.orientation, 6);
  Attitude a;
  a.roll = 0.25f;
  a.yaw = -1.5f;
  const Attitude ab = decode_attitude(payload(a));
  EXPECT_FLOAT_EQ(ab.roll, 0.25f);
  EXPECT_FLOAT_EQ(ab.yaw, -1.5f);
}

TEST(MavlinkDriver, ManualControlFollowsTheCommandInMavlinkConventions) {
  MavlinkConfig c;
  c.full_forward_mps = 1.0;
  c.full_yaw_radps = 1.0;
  c.full_vertical_mps = 0.5;
  BodyCommand k;
  k.linear_mps = 0.5;
  k.angular_radps = 0.25;  // counter-clockwise (ENU)
  k.vertical_mps = -0.25;  // down
  const ManualControl m = manual_control_for(c, k);
  EXPECT_EQ(m.x, 500);
  EXPECT_EQ(m.r, -250);  // MAVLink's r is clockwise
  EXPECT_EQ(m.z, 250);   // 500 neutral, 0 full down
  EXPECT_EQ(m.target, c.target_system);
  k.linear_mps = 9;
  EXPECT_EQ(manual_control_for(c, k).x, 1000);
  EXPECT_EQ(manual_control_for(c, BodyCommand{}).z, 500);
}

TEST(MavlinkDriver, OnlyAFailsafeThatActsCountsAsOne) {
  VehicleFailsafe f;
  EXPECT_EQ(failsafe_on_silence(f), "");  // nothing read: nothing known to stop it
  f.pilot_input = 1;                      // warn only
  f.pilot_timeout = 1.0;
  f.gcs_enable = 1;
  EXPECT_EQ(failsafe_on_silence(f), "");
  EXPECT_EQ(describe_failsafe_params(f),
            "FS_PILOT_INPUT = 1, FS_PILOT_TIMEOUT = 1, FS_GCS_ENABLE = 1, FS_GCS_TIMEOUT not read");
  f.pilot_input = 2;
  EXPECT_EQ(failsafe_on_silence(f), "FS_PILOT_INPUT = 2: disarms after FS_PILOT_TIMEOUT = 1 s without MANUAL_CONTROL");
  f.pilot_input = 0;
  f.gcs_enable = 4;
  f.gcs_timeout = 2.5;
  EXPECT_EQ(failsafe_on_silence(f), "FS_GCS_ENABLE = 4: surfaces after FS_GCS_TIMEOUT = 2.5 s without a GCS heartbeat");
  f.gcs_enable = 5;  // not an ArduSub action
  EXPECT_EQ(failsafe_on_silence(f), "");
}

TEST(MavlinkDriver, ThrustersAreNeutralWhenEveryUsedOutputIsNear1500) {
  ServoOutputRaw s;
  s.servo = {1500, 1510, 1490, 1500, 0, 0, 0, 0};  // 0: output not used
  EXPECT_TRUE(thrusters_neutral(s, 25));
  s.servo[2] = 1400;
  EXPECT_FALSE(thrusters_neutral(s, 25));
  EXPECT_TRUE(thrusters_neutral(s, 100));
}

}  // namespace
}  // namespace levyswarm::hw_bridge::mavlink
