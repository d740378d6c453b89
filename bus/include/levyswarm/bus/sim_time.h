#pragma once
// Simulated time on the wire: builtin_interfaces/Time (sec, nanosec).

#include <cmath>
#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace levyswarm::bus {

/// Simulated time in seconds as a ROS time stamp, rounded to the nanosecond.
inline builtin_interfaces::msg::Time to_stamp(double time_s) {
  builtin_interfaces::msg::Time t;
  const auto ns = static_cast<int64_t>(std::llround(time_s * 1e9));
  t.sec(static_cast<int32_t>(ns / 1000000000));
  t.nanosec(static_cast<uint32_t>(ns % 1000000000));
  return t;
}

/// Nanoseconds since the start of the run.
inline int64_t stamp_ns(const builtin_interfaces::msg::Time& t) {
  return static_cast<int64_t>(t.sec()) * 1000000000 + t.nanosec();
}

/// The stamp of lockstep step k: k * dt, in nanoseconds (exact for dt a whole number of ns).
inline int64_t step_stamp_ns(uint64_t step, double dt_s) {
  return static_cast<int64_t>(step) * std::llround(dt_s * 1e9);
}

inline builtin_interfaces::msg::Time step_stamp(uint64_t step, double dt_s) {
  builtin_interfaces::msg::Time t;
  const int64_t ns = step_stamp_ns(step, dt_s);
  t.sec(static_cast<int32_t>(ns / 1000000000));
  t.nanosec(static_cast<uint32_t>(ns % 1000000000));
  return t;
}

}  // namespace levyswarm::bus
