#include "levyswarm/bus/run_status.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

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

StatusVerdict take_status(eprosima::fastdds::dds::DataReader& reader, uint64_t run_hash) {
  StatusVerdict all;
  levyswarm_msgs::msg::RunStatus s;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader.take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    StatusVerdict v = judge_status(s, run_hash);
    all.ends_run |= v.ends_run;
    if (!v.error.empty()) all.error = std::move(v.error);
  }
  return all;
}

}  // namespace levyswarm::bus
