#pragma once
// Topic names of the bus (DESIGN.md, "Processes and the bus"): ROS 2 conventions, "rt/" prefix,
// one namespace per robot.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace levyswarm::bus {

inline constexpr const char* kClockTopic = "rt/clock";
inline constexpr const char* kBeaconsTopic = "rt/swarm/beacons";
inline constexpr const char* kClaimsTopic = "rt/swarm/claims";
inline constexpr const char* kClaimAcksTopic = "rt/swarm/claim_acks";
inline constexpr const char* kGroundTruthTopic = "rt/swarm/ground_truth";
inline constexpr const char* kStatusTopic = "rt/swarm/status";
inline constexpr const char* kArenaTopic = "rt/swarm/arena";

/// rt/robot_<id>/sensors: body -> brain.
std::string sensors_topic(int32_t robot_id);
/// rt/robot_<id>/cmd_motion: brain -> body.
std::string cmd_motion_topic(int32_t robot_id);
/// rt/robot_<id>/state: brain -> recorder, viewers (the controller's mode).
std::string robot_state_topic(int32_t robot_id);

/// A group of robots first..last whose lockstep topics are shared (lockstep.robots_per_topic).
struct RobotGroup {
  int32_t first = 0;
  int32_t last = 0;
  bool operator==(const RobotGroup&) const = default;
};
/// Robots 0..robots-1 in groups of per_topic (the last may be smaller); per_topic 1: one each.
std::vector<RobotGroup> robot_groups(int32_t robots, int32_t per_topic);
/// rt/swarm/robots_<first>_<last>/sensors (levyswarm_msgs/SensorsBatch): body -> brains.
std::string group_sensors_topic(const RobotGroup& g);
/// rt/swarm/robots_<first>_<last>/cmd_motion (levyswarm_msgs/CommandBatch): brains -> body.
std::string group_cmd_motion_topic(const RobotGroup& g);

/// The participant name of an agent process hosting robots first..last (not every id between
/// need be hosted): "agent_<first>", or "agent_<first>-<last>" when last > first. The world reads
/// it back (agent_robots_of) to tell "no agent process seen" from "its topics did not match".
std::string agent_participant_name(int32_t first, int32_t last);
/// The robot range (first, last) of an agent participant's name; nothing for any other name.
std::optional<std::pair<int32_t, int32_t>> agent_robots_of(const std::string& participant_name);

/// Participant ids (FASTDDS-NOTES trap 2: automatic ids give up near 100 per host and domain).
inline constexpr int kWorldParticipantId = 0;
inline constexpr int kBeaconParticipantId = 1;
inline constexpr int kLauncherParticipantId = 2;
/// A run's own recorder and view (levyswarm run --record / --view).
inline constexpr int kObserverParticipantId = 3;
inline constexpr int kFirstAgentParticipantId = 4;
/// Bridges count down from here (robot i: 119 - i), clear of the agents' ids counting up;
/// 119 is the last id whose ports stay inside the domain's block of 250.
inline constexpr int kLastBridgeParticipantId = 119;

/// What a process is in a run: its participant's name and explicit id follow from it, here
/// and nowhere else.
enum class Role { kWorld, kBeacon, kAgent, kBridge };
struct ParticipantIdentity {
  std::string name;
  int participant_id = -1;
};
/// kAgent: robots first..last (agent_participant_name, id kFirstAgentParticipantId + first);
/// kBridge: robot first ("bridge_<id>", ids counting down from kLastBridgeParticipantId, never
/// below the agents' first); kWorld, kBeacon: "world", "beacon" with their fixed ids.
ParticipantIdentity identity_of(Role role, int32_t first = -1, int32_t last = -1);

/// Phases of rt/swarm/status.
enum class RunPhase : uint8_t { kWaiting = 0, kRunning = 1, kFinished = 2, kFailed = 3 };

}  // namespace levyswarm::bus
