#pragma once
// Checks of samples from the bus before they reach the physics or a controller. Whoever sends
// them (a buggy brain, an intruder past the access control, a corrupted link), a bad sample is
// rejected and counted, never applied, and never throws.

#include <cstdint>
#include <vector>

#include "geometry_msgs/msg/TwistStamped.h"
#include "levyswarm/bus/topics.h"
#include "levyswarm_msgs/msg/Sensors.h"

namespace levyswarm::bus {

/// Larger than any robot drives, far below where arithmetic on it could overflow.
inline constexpr double kMaxCommandSpeedMps = 100.0;
inline constexpr double kMaxCommandTurnRadps = 100.0;

enum class CommandVerdict : uint8_t {
  kAccepted = 0,
  kBadStamp,    ///< negative, nanosec >= 1e9, or not a whole step k * dt
  kNonFinite,   ///< NaN or Inf in linear.x, linear.z or angular.z
  kOutOfRange,  ///< |speed| > kMaxCommandSpeedMps or |turn rate| > kMaxCommandTurnRadps
};

/// The verdict on a motion command. Unless kBadStamp, step is the lockstep step it answers.
/// dt_ns is the physics step in nanoseconds (> 0).
CommandVerdict check_command(const geometry_msgs::msg::TwistStamped& m, int64_t dt_ns, uint64_t& step);

/// Largest sequences a sensor frame may carry (a frame beyond them is not from our world).
inline constexpr std::size_t kMaxIrSensors = 64;
inline constexpr std::size_t kMaxFrameEntries = 100000;

/// True if a sensor frame is fit for a controller: finite numbers, ranges in [0, max], sane
/// sizes, a positive control period. The step itself is the caller's to judge.
bool check_sensors(const levyswarm_msgs::msg::Sensors& m);

/// True if a group's sample (SensorsBatch, CommandBatch) pairs every id with one entry and
/// every id is of the group g: an entry for another robot would act for a robot its sender does
/// not host. A robot may appear twice (an agent that handled a resent frame and the next step's
/// together answers both in one sample): each entry is then judged on its own, by its step.
bool check_group_ids(const std::vector<int32_t>& ids, std::size_t entries, const RobotGroup& g);

}  // namespace levyswarm::bus
