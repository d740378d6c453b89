#pragma once
// What a process other than the world makes of rt/swarm/status.

#include <cstdint>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>

#include "levyswarm_msgs/msg/RunStatus.h"

namespace levyswarm::bus {

/// levyswarm-world's exit code when its discovery barrier timed out (nothing was simulated), so
/// that a launcher can tell it from other failures.
inline constexpr int kExitDiscoveryFailed = 3;

struct StatusVerdict {
  bool ends_run = false;  ///< the run finished or failed, or this process must not take part
  std::string error;      ///< non-empty: this process was started for another configuration
};

/// Judges a status sample against the configuration hash this process resolved.
StatusVerdict judge_status(const levyswarm_msgs::msg::RunStatus& status, uint64_t run_hash);

/// Takes every status sample waiting on reader (an rt/swarm/status reader) and judges them:
/// the run ends if any says so; the error is the last one.
StatusVerdict take_status(eprosima::fastdds::dds::DataReader& reader, uint64_t run_hash);

}  // namespace levyswarm::bus
