#include "levyswarm/bus/run_status.h"

#include <cstdio>
#include <cstring>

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

StatusVerdict judge_statuses(const std::vector<levyswarm_msgs::msg::RunStatus>& statuses,
                             uint64_t run_hash, bool& own_run_seen) {
  for (const auto& s : statuses) own_run_seen |= s.config_hash() == run_hash;
  StatusVerdict all;
  for (const auto& s : statuses) {
    if (own_run_seen && s.config_hash() != run_hash) continue;
    StatusVerdict v = judge_status(s, run_hash);
    all.ends_run |= v.ends_run;
    if (!v.error.empty()) all.error = std::move(v.error);
  }
  return all;
}

StatusVerdict take_status(eprosima::fastdds::dds::DataReader& reader, uint64_t run_hash,
                          bool& own_run_seen) {
  std::vector<levyswarm_msgs::msg::RunStatus> statuses;
  levyswarm_msgs::msg::RunStatus s;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader.take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK)
    if (info.valid_data) statuses.push_back(s);
  return judge_statuses(statuses, run_hash, own_run_seen);
}

namespace {
constexpr char kRunPrefix[] = "levyswarm-run ";
}

std::vector<uint8_t> run_user_data(uint64_t run_hash) {
  char text[sizeof kRunPrefix + 16];
  std::snprintf(text, sizeof text, "%s%016llx", kRunPrefix, static_cast<unsigned long long>(run_hash));
  return std::vector<uint8_t>(text, text + std::strlen(text));
}

std::optional<uint64_t> run_hash_of(const std::vector<uint8_t>& user_data) {
  const std::string text(user_data.begin(), user_data.end());
  const std::size_t n = sizeof kRunPrefix - 1;
  if (text.size() != n + 16 || text.compare(0, n, kRunPrefix) != 0) return std::nullopt;
  uint64_t hash = 0;
  for (std::size_t i = n; i < text.size(); ++i) {
    const char c = text[i];
    const int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (digit < 0) return std::nullopt;
    hash = hash << 4 | static_cast<uint64_t>(digit);
  }
  return hash;
}

void OtherRuns::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                         eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status != Status::DISCOVERED_PARTICIPANT) return;
  const auto& data = info.info.m_userData;
  const auto hash = run_hash_of(std::vector<uint8_t>(data.begin(), data.end()));
  if (!hash || *hash == run_hash_) return;
  std::lock_guard lock(mutex_);
  prefixes_.insert(info.info.m_guid.guidPrefix);
}

bool OtherRuns::from_other_run(const eprosima::fastdds::dds::SampleInfo& info) {
  return of_other_run(info.sample_identity.writer_guid().guidPrefix);
}

bool OtherRuns::of_other_run(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::lock_guard lock(mutex_);
  return !prefixes_.empty() && prefixes_.count(prefix) > 0;
}

}  // namespace levyswarm::bus
