#include "levyswarm/codec/codec.h"

namespace levyswarm::codec {

// A field added to the frame or the command must be added here and to the round-trip test too
// (tests/unit/codec/codec_test.cc); their sizes on this ABI are the reminder.
static_assert(sizeof(agents::SensorFrame) == 120, "SensorFrame changed: update the codec and its test");
static_assert(sizeof(agents::BodyCommand) == 32, "BodyCommand changed: update the codec and its test");

void to_msg(const agents::SensorFrame& f, const builtin_interfaces::msg::Time& stamp,
            const std::string& frame_id, levyswarm_msgs::msg::Sensors& m) {
  m.header().stamp(stamp);
  m.header().frame_id(frame_id);
  m.step(f.step);
  m.dt(f.dt_s);
  m.ir_ranges(f.ir_ranges_m);
  m.ir_max_range(f.ir_max_range_m);
  auto& ns = m.neighbours();
  ns.resize(f.neighbours.size());
  for (std::size_t i = 0; i < f.neighbours.size(); ++i) {
    const auto& n = f.neighbours[i];
    ns[i].id(n.id);
    ns[i].range(n.range_m);
    ns[i].bearing(n.bearing_rad);
    ns[i].elevation(n.elevation_rad);
  }
  auto& bs = m.beacons();
  bs.resize(f.beacons.size());
  for (std::size_t i = 0; i < f.beacons.size(); ++i) {
    const auto& b = f.beacons[i];
    bs[i].target_id(b.target_id);
    bs[i].range(b.range_m);
    bs[i].bearing(b.bearing_rad);
    bs[i].elevation(b.elevation_rad);
    bs[i].repelling(b.repelling);
  }
  m.clearance_below(f.clearance_below_m);
  m.clearance_above(f.clearance_above_m);
}

void from_msg(const levyswarm_msgs::msg::Sensors& m, agents::SensorFrame& f) {
  f.step = m.step();
  f.time_s = static_cast<double>(m.header().stamp().sec()) + m.header().stamp().nanosec() * 1e-9;
  f.dt_s = m.dt();
  f.ir_ranges_m.assign(m.ir_ranges().begin(), m.ir_ranges().end());
  f.ir_max_range_m = m.ir_max_range();
  f.neighbours.clear();
  for (const auto& n : m.neighbours()) f.neighbours.push_back({n.id(), n.range(), n.bearing(), n.elevation()});
  f.beacons.clear();
  for (const auto& b : m.beacons())
    f.beacons.push_back({b.target_id(), b.range(), b.bearing(), b.elevation(), b.repelling()});
  f.clearance_below_m = m.clearance_below();
  f.clearance_above_m = m.clearance_above();
}

void to_msg(const agents::BodyCommand& c, const builtin_interfaces::msg::Time& stamp,
            const std::string& frame_id, geometry_msgs::msg::TwistStamped& m) {
  m.header().stamp(stamp);
  m.header().frame_id(frame_id);
  m.twist().linear().x(c.linear_mps);
  m.twist().linear().z(c.vertical_mps);
  m.twist().angular().z(c.angular_radps);
}

agents::BodyCommand from_msg(const geometry_msgs::msg::TwistStamped& m) {
  agents::BodyCommand c;
  c.linear_mps = m.twist().linear().x();
  c.angular_radps = m.twist().angular().z();
  c.vertical_mps = m.twist().linear().z();
  return c;
}

}  // namespace levyswarm::codec
