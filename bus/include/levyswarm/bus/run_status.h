#pragma once
// What a process other than the world makes of rt/swarm/status.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <mutex>
#include <set>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "levyswarm/bus/exit_codes.h"
#include "levyswarm_msgs/msg/RunStatus.h"

namespace levyswarm::bus {

/// This process was started for another configuration than the world's: it must not take part
/// (its main exits with kExitRefused).
struct Refused : ExitError {
  explicit Refused(const std::string& what) : ExitError(kExitRefused, what) {}
};

struct StatusVerdict {
  bool ends_run = false;  ///< the run finished or failed, or this process must not take part
  std::string error;      ///< non-empty: this process was started for another configuration
};

/// Judges a status sample against the configuration hash this process resolved.
StatusVerdict judge_status(const levyswarm_msgs::msg::RunStatus& status, uint64_t run_hash);

/// Judges statuses that arrived together: the run ends if any says so; the error is the last
/// one. Once this process has seen its own run's world (own_run_seen, kept by the caller across
/// calls), a status of another configuration is another run's on this domain: ignored, not an
/// error. Before that, it means this process was started with other flags.
StatusVerdict judge_statuses(const std::vector<levyswarm_msgs::msg::RunStatus>& statuses,
                             uint64_t run_hash, bool& own_run_seen);

/// Takes every status sample waiting on reader (an rt/swarm/status reader) and judges them
/// (judge_statuses).
StatusVerdict take_status(eprosima::fastdds::dds::DataReader& reader, uint64_t run_hash,
                          bool& own_run_seen);

/// A participant's user data naming its run: "levyswarm-run <16 hex digits>".
std::vector<uint8_t> run_user_data(uint64_t run_hash);

/// The run hash in a participant's user data; none if it names no run (another program).
std::optional<uint64_t> run_hash_of(const std::vector<uint8_t>& user_data);

/// A participant's discovery listener (BusOptions::discovery_listener) that remembers every
/// participant announcing another run, so that a process never acts on that run's samples.
/// A participant that announces no run (a ROS 2 tool, another vendor) is taken as this run's.
class OtherRuns : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit OtherRuns(uint64_t run_hash) : run_hash_(run_hash) {}
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  /// Whether this sample's writer belongs to a participant of another run.
  bool from_other_run(const eprosima::fastdds::dds::SampleInfo& info);
  /// Whether this participant (a remote endpoint's GUID prefix) announced another run.
  bool of_other_run(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);
  uint64_t run_hash() const { return run_hash_; }

 private:
  const uint64_t run_hash_;
  std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> prefixes_;
};

}  // namespace levyswarm::bus
