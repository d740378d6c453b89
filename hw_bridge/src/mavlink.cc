#include "levyswarm/hw_bridge/mavlink.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace levyswarm::hw_bridge::mavlink {

namespace {

constexpr std::size_t kHeaderV2 = 10;  // STX..msgid
constexpr uint8_t kIncompatSigned = 0x01;

class Writer {
 public:
  template <class T>
  Writer& put(T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // MAVLink is little-endian, as is every host we build for
    out.insert(out.end(), b, b + sizeof(T));
    return *this;
  }
  // A char[16] field: the bytes, NUL-padded (no terminator when all 16 are used).
  Writer& chars16(const std::string& v) {
    for (std::size_t i = 0; i < 16; ++i) out.push_back(i < v.size() ? static_cast<uint8_t>(v[i]) : 0);
    return *this;
  }
  std::vector<uint8_t> out;
};

class Reader {
 public:
  Reader(const std::vector<uint8_t>& p, std::size_t full) : p_(p) { p_.resize(std::max(full, p.size()), 0); }
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, p_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string chars16() {
    std::string v;
    for (std::size_t i = 0; i < 16 && p_[at_ + i] != 0; ++i) v.push_back(static_cast<char>(p_[at_ + i]));
    at_ += 16;
    return v;
  }

 private:
  std::vector<uint8_t> p_;
  std::size_t at_ = 0;
};

static_assert(sizeof(float) == 4);

}  // namespace

std::optional<uint8_t> crc_extra(uint32_t msgid) {
  switch (msgid) {
    case kHeartbeatId: return kHeartbeatCrcExtra;
    case kAttitudeId: return kAttitudeCrcExtra;
    case kParamRequestReadId: return kParamRequestReadCrcExtra;
    case kParamValueId: return kParamValueCrcExtra;
    case kServoOutputRawId: return kServoOutputRawCrcExtra;
    case kManualControlId: return kManualControlCrcExtra;
    case kDistanceSensorId: return kDistanceSensorCrcExtra;
    default: return std::nullopt;
  }
}

uint16_t crc_accumulate(const uint8_t* data, std::size_t n, uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i) {
    uint8_t tmp = static_cast<uint8_t>(data[i] ^ (crc & 0xFF));
    tmp = static_cast<uint8_t>(tmp ^ (tmp << 4));
    crc = static_cast<uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
  }
  return crc;
}

std::vector<uint8_t> encode(const Frame& f, uint8_t extra) {
  std::size_t len = f.payload.size();
  while (len > 1 && f.payload[len - 1] == 0) --len;  // v2 payload truncation, at least one byte
  std::vector<uint8_t> out;
  out.reserve(kHeaderV2 + len + 2);
  out.push_back(kStxV2);
  out.push_back(static_cast<uint8_t>(len));
  out.push_back(0);  // incompat flags: unsigned
  out.push_back(0);  // compat flags
  out.push_back(f.seq);
  out.push_back(f.sysid);
  out.push_back(f.compid);
  out.push_back(static_cast<uint8_t>(f.msgid & 0xFF));
  out.push_back(static_cast<uint8_t>((f.msgid >> 8) & 0xFF));
  out.push_back(static_cast<uint8_t>((f.msgid >> 16) & 0xFF));
  out.insert(out.end(), f.payload.begin(), f.payload.begin() + static_cast<std::ptrdiff_t>(len));
  uint16_t crc = crc_accumulate(out.data() + 1, out.size() - 1);
  crc = crc_accumulate(&extra, 1, crc);
  out.push_back(static_cast<uint8_t>(crc & 0xFF));
  out.push_back(static_cast<uint8_t>(crc >> 8));
  return out;
}

void Parser::feed(const uint8_t* data, std::size_t n) {
  if (whole_) buffer_.clear();
  whole_ = false;
  buffer_.insert(buffer_.end(), data, data + n);
}

void Parser::feed_datagram(const uint8_t* data, std::size_t n) {
  buffer_.assign(data, data + n);
  whole_ = true;
}

std::optional<Frame> Parser::next() {
  for (;;) {
    // Resynchronise on the next v2 start byte.
    std::size_t start = 0;
    while (start < buffer_.size() && buffer_[start] != kStxV2) ++start;
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
    if (buffer_.size() < kHeaderV2 + 2) return std::nullopt;
    const std::size_t len = buffer_[1];
    const bool signed_frame = (buffer_[2] & kIncompatSigned) != 0;
    const std::size_t total = kHeaderV2 + len + 2 + (signed_frame ? 13 : 0);
    // A datagram holds whole frames: a start byte whose frame runs past its end is noise.
    const bool cannot_be = (buffer_[2] & ~kIncompatSigned) != 0 || (whole_ && buffer_.size() < total);
    if (cannot_be) {
      buffer_.erase(buffer_.begin());
      continue;
    }
    if (buffer_.size() < total) return std::nullopt;
    Frame f;
    f.seq = buffer_[4];
    f.sysid = buffer_[5];
    f.compid = buffer_[6];
    f.msgid = buffer_[7] | (buffer_[8] << 8) | (static_cast<uint32_t>(buffer_[9]) << 16);
    const auto extra = crc_extra(f.msgid);
    if (!extra) {
      // Unverifiable: it may be noise whose "length" would swallow a real frame behind it, so
      // only the start byte goes.
      ++unknown_;
      buffer_.erase(buffer_.begin());
      continue;
    }
    uint16_t crc = crc_accumulate(buffer_.data() + 1, kHeaderV2 - 1 + len);
    crc = crc_accumulate(&*extra, 1, crc);
    const uint16_t got = static_cast<uint16_t>(buffer_[kHeaderV2 + len] | (buffer_[kHeaderV2 + len + 1] << 8));
    if (crc != got) {
      // Not a frame after all (or a damaged one): skip this start byte only.
      ++bad_crc_;
      buffer_.erase(buffer_.begin());
      continue;
    }
    f.payload.assign(buffer_.begin() + kHeaderV2, buffer_.begin() + static_cast<std::ptrdiff_t>(kHeaderV2 + len));
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(total));
    return f;
  }
}

std::vector<uint8_t> payload(const Heartbeat& m) {
  return Writer{}.put(m.custom_mode).put(m.type).put(m.autopilot).put(m.base_mode).put(m.system_status)
      .put(m.mavlink_version).out;
}

std::vector<uint8_t> payload(const ManualControl& m) {
  return Writer{}.put(m.x).put(m.y).put(m.z).put(m.r).put(m.buttons).put(m.target).out;
}

std::vector<uint8_t> payload(const Attitude& m) {
  return Writer{}.put(m.time_boot_ms).put(m.roll).put(m.pitch).put(m.yaw).put(m.rollspeed)
      .put(m.pitchspeed).put(m.yawspeed).out;
}

std::vector<uint8_t> payload(const DistanceSensor& m) {
  return Writer{}.put(m.time_boot_ms).put(m.min_distance).put(m.max_distance).put(m.current_distance)
      .put(m.type).put(m.id).put(m.orientation).put(m.covariance).out;
}

std::vector<uint8_t> payload(const ParamRequestRead& m) {
  return Writer{}.put(m.param_index).put(m.target_system).put(m.target_component).chars16(m.param_id).out;
}

std::vector<uint8_t> payload(const ParamValue& m) {
  return Writer{}.put(m.param_value).put(m.param_count).put(m.param_index).chars16(m.param_id).put(m.param_type).out;
}

std::vector<uint8_t> payload(const ServoOutputRaw& m) {
  Writer w;
  w.put(m.time_usec);
  for (uint16_t v : m.servo) w.put(v);
  return w.put(m.port).out;
}

ParamRequestRead decode_param_request_read(const std::vector<uint8_t>& p) {
  Reader r(p, 20);
  ParamRequestRead m;
  m.param_index = r.get<int16_t>();
  m.target_system = r.get<uint8_t>();
  m.target_component = r.get<uint8_t>();
  m.param_id = r.chars16();
  return m;
}

ParamValue decode_param_value(const std::vector<uint8_t>& p) {
  Reader r(p, 25);
  ParamValue m;
  m.param_value = r.get<float>();
  m.param_count = r.get<uint16_t>();
  m.param_index = r.get<uint16_t>();
  m.param_id = r.chars16();
  m.param_type = r.get<uint8_t>();
  return m;
}

ServoOutputRaw decode_servo_output_raw(const std::vector<uint8_t>& p) {
  Reader r(p, 21);
  ServoOutputRaw m;
  m.time_usec = r.get<uint32_t>();
  for (auto& v : m.servo) v = r.get<uint16_t>();
  m.port = r.get<uint8_t>();
  return m;
}

Heartbeat decode_heartbeat(const std::vector<uint8_t>& p) {
  Reader r(p, 9);
  Heartbeat m;
  m.custom_mode = r.get<uint32_t>();
  m.type = r.get<uint8_t>();
  m.autopilot = r.get<uint8_t>();
  m.base_mode = r.get<uint8_t>();
  m.system_status = r.get<uint8_t>();
  m.mavlink_version = r.get<uint8_t>();
  return m;
}

ManualControl decode_manual_control(const std::vector<uint8_t>& p) {
  Reader r(p, 11);
  ManualControl m;
  m.x = r.get<int16_t>();
  m.y = r.get<int16_t>();
  m.z = r.get<int16_t>();
  m.r = r.get<int16_t>();
  m.buttons = r.get<uint16_t>();
  m.target = r.get<uint8_t>();
  return m;
}

Attitude decode_attitude(const std::vector<uint8_t>& p) {
  Reader r(p, 28);
  Attitude m;
  m.time_boot_ms = r.get<uint32_t>();
  m.roll = r.get<float>();
  m.pitch = r.get<float>();
  m.yaw = r.get<float>();
  m.rollspeed = r.get<float>();
  m.pitchspeed = r.get<float>();
  m.yawspeed = r.get<float>();
  return m;
}

DistanceSensor decode_distance_sensor(const std::vector<uint8_t>& p) {
  Reader r(p, 14);
  DistanceSensor m;
  m.time_boot_ms = r.get<uint32_t>();
  m.min_distance = r.get<uint16_t>();
  m.max_distance = r.get<uint16_t>();
  m.current_distance = r.get<uint16_t>();
  m.type = r.get<uint8_t>();
  m.id = r.get<uint8_t>();
  m.orientation = r.get<uint8_t>();
  m.covariance = r.get<uint8_t>();
  return m;
}

}  // namespace levyswarm::hw_bridge::mavlink
