#include "levyswarm/bus/sample_check.h"

#include <cmath>

#include "levyswarm/bus/sim_time.h"

namespace levyswarm::bus {

CommandVerdict check_command(const geometry_msgs::msg::TwistStamped& m, int64_t dt_ns, uint64_t& step) {
  const auto& stamp = m.header().stamp();
  if (stamp.sec() < 0 || stamp.nanosec() >= 1000000000u || dt_ns <= 0) return CommandVerdict::kBadStamp;
  const int64_t ns = stamp_ns(stamp);
  if (ns % dt_ns != 0) return CommandVerdict::kBadStamp;
  step = static_cast<uint64_t>(ns / dt_ns);
  const double v = m.twist().linear().x();
  const double vz = m.twist().linear().z();
  const double w = m.twist().angular().z();
  if (!std::isfinite(v) || !std::isfinite(vz) || !std::isfinite(w)) return CommandVerdict::kNonFinite;
  if (std::abs(v) > kMaxCommandSpeedMps || std::abs(vz) > kMaxCommandSpeedMps ||
      std::abs(w) > kMaxCommandTurnRadps)
    return CommandVerdict::kOutOfRange;
  return CommandVerdict::kAccepted;
}

bool check_sensors(const levyswarm_msgs::msg::Sensors& m) {
  const double max_range = m.ir_max_range();
  if (!std::isfinite(max_range) || max_range <= 0.0) return false;
  if (!std::isfinite(m.dt()) || m.dt() <= 0.0) return false;
  if (m.header().stamp().nanosec() >= 1000000000u || m.header().stamp().sec() < 0) return false;
  if (m.ir_ranges().size() > kMaxIrSensors || m.neighbours().size() > kMaxFrameEntries ||
      m.beacons().size() > kMaxFrameEntries)
    return false;
  for (double r : m.ir_ranges())
    if (!std::isfinite(r) || r < 0.0 || r > max_range) return false;
  for (const auto& n : m.neighbours())
    if (!std::isfinite(n.range()) || n.range() < 0.0 || !std::isfinite(n.bearing()) ||
        !std::isfinite(n.elevation()))
      return false;
  for (const auto& b : m.beacons())
    if (!std::isfinite(b.range()) || b.range() < 0.0 || !std::isfinite(b.bearing()) ||
        !std::isfinite(b.elevation()))
      return false;
  // Clearances are "large" in 2D, but never NaN.
  return !std::isnan(m.clearance_below()) && !std::isnan(m.clearance_above());
}

bool check_group_ids(const std::vector<int32_t>& ids, std::size_t entries, const RobotGroup& g) {
  if (ids.size() != entries || g.last < g.first) return false;
  for (int32_t id : ids)
    if (id < g.first || id > g.last) return false;
  return true;
}

}  // namespace levyswarm::bus
