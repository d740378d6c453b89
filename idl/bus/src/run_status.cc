#include "levyswarm/bus/run_status.h"

#include "levyswarm/bus/topics.h"

namespace levyswarm::bus {

StatusVerdict judge_status(const levyswarm_msgs::msg::RunStatus& s, uint64_t run_hash) {
  StatusVerdict v;
  if (s.config_hash() != run_hash)
    v.error = "the world runs a different configuration (seed " + std::to_string(s.seed()) + ", " +
              std::to_string(s.robots()) +
              " robots); start every process with the same scenario and flags";
  const auto phase = static_cast<RunPhase>(s.phase());
  v.ends_run = !v.error.empty() || phase == RunPhase::kFinished || phase == RunPhase::kFailed;
  return v;
}

}  // namespace levyswarm::bus
