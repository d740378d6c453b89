#include "levyswarm/bus/topics.h"

#include <algorithm>
#include <charconv>
#include <string_view>

namespace levyswarm::bus {

std::string sensors_topic(int32_t robot_id) {
  return "rt/robot_" + std::to_string(robot_id) + "/sensors";
}

std::string cmd_motion_topic(int32_t robot_id) {
  return "rt/robot_" + std::to_string(robot_id) + "/cmd_motion";
}

std::string robot_state_topic(int32_t robot_id) {
  return "rt/robot_" + std::to_string(robot_id) + "/state";
}

std::vector<RobotGroup> robot_groups(int32_t robots, int32_t per_topic) {
  std::vector<RobotGroup> groups;
  const int32_t k = std::max<int32_t>(per_topic, 1);
  for (int32_t first = 0; first < robots; first += k) groups.push_back({first, std::min(robots, first + k) - 1});
  return groups;
}

std::string group_sensors_topic(const RobotGroup& g) {
  return "rt/swarm/robots_" + std::to_string(g.first) + "_" + std::to_string(g.last) + "/sensors";
}

std::string group_cmd_motion_topic(const RobotGroup& g) {
  return "rt/swarm/robots_" + std::to_string(g.first) + "_" + std::to_string(g.last) + "/cmd_motion";
}

std::string agent_participant_name(int32_t first, int32_t last) {
  return "agent_" + std::to_string(first) + (last > first ? "-" + std::to_string(last) : "");
}

std::optional<std::pair<int32_t, int32_t>> agent_robots_of(const std::string& participant_name) {
  constexpr std::string_view kPrefix = "agent_";
  const std::string_view name(participant_name);
  if (name.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  const char* p = name.data() + kPrefix.size();
  const char* end = name.data() + name.size();
  int32_t first = -1;
  auto [after_first, ec] = std::from_chars(p, end, first);
  if (ec != std::errc() || after_first == p || first < 0) return std::nullopt;
  if (after_first == end) return std::pair{first, first};
  if (*after_first != '-') return std::nullopt;
  int32_t last = -1;
  auto [after_last, ec2] = std::from_chars(after_first + 1, end, last);
  if (ec2 != std::errc() || after_last != end || last < first) return std::nullopt;
  return std::pair{first, last};
}

ParticipantIdentity identity_of(Role role, int32_t first, int32_t last) {
  switch (role) {
    case Role::kWorld: return {"world", kWorldParticipantId};
    case Role::kBeacon: return {"beacon", kBeaconParticipantId};
    case Role::kAgent: return {agent_participant_name(first, last), kFirstAgentParticipantId + first};
    case Role::kBridge:
      // An automatic id could take the world's or an agent's explicit one (FASTDDS-NOTES trap 2).
      return {"bridge_" + std::to_string(first), std::max(kFirstAgentParticipantId - 1, kLastBridgeParticipantId - first)};
  }
  return {};
}

}  // namespace levyswarm::bus
