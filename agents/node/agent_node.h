#pragma once
// One or more robots' brains on the bus. Each brain subscribes rt/robot_<id>/sensors, answers
// every frame with a command on rt/robot_<id>/cmd_motion stamped with the frame's step, and
// sends claims on rt/swarm/claims. It knows nothing of the world: a real body (hw_bridge) looks
// the same.

#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "levyswarm/agents/brain.h"
#include "levyswarm/agents/controller.h"
#include "levyswarm/bus/participant.h"
#include "levyswarm/bus/topics.h"

namespace levyswarm::agent_node {

struct AgentNodeOptions {
  bus::BusOptions bus;
  std::vector<int32_t> robot_ids;  ///< the robots this process hosts (one by default)
  uint64_t seed = 1;               ///< trial seed: robot i's stream is (seed, i)
  /// Wall-clock wait for the beacon's acknowledgement of a claim before answering anyway, in s.
  /// Longer than the world's step deadline (5 s): while the beacon is out of reach the world,
  /// not the agent, gives up on the step (the robot is held and the run says it is incomplete);
  /// a command sent ahead of its claim's ack would let the world close the step before the
  /// beacon heard the claim, and the claim would be lost (a 3 s network cut did that at 2 s).
  double claim_ack_timeout_s = 6.0;
  /// The lockstep's shape, from the run's configuration: physics steps per control step, the
  /// actuation delay in control steps (the world keeps that many steps in flight, and this
  /// robot's frames are answered in step order), and the physics step in ns (lockstep frames
  /// are stamped step x dt; a real-time body's are not).
  int control_period_steps = 1;
  int actuation_delay_steps = 0;
  int64_t dt_ns = 0;
  /// lockstep.robots_per_topic and the run's robot count: with K > 1 the hosted robots' frames
  /// and commands travel per group (bus::robot_groups(robots, K)), and this process must host
  /// whole groups.
  int robots_per_topic = 1;
  int robots = 0;
};

struct AgentStats {
  uint64_t frames = 0;            ///< sensor frames answered
  uint64_t duplicate_frames = 0;  ///< frames of a step already answered (its command repeated)
  uint64_t rejected_frames = 0;   ///< malformed frames (bus::check_sensors), never answered
  uint64_t rejected_groups = 0;   ///< a group's samples whose ids do not pair with their frames
  uint64_t claims = 0;
  uint64_t ack_timeouts = 0;
  uint64_t superseded = 0;        ///< held commands dropped for a newer frame (real-time bodies)
  uint64_t skipped_gaps = 0;      ///< missing frames the world gave up on (the robot was held)
  uint64_t other_run = 0;         ///< frames and acks from another run's processes, ignored
  /// Each hosted robot's controller counters at the end, by ascending robot id (none for a
  /// brain that keeps none).
  std::vector<std::pair<int32_t, agents::ControllerCounters>> controller;
  /// Each hosted robot whose brain failed: (robot id, step, the fault's one line), by id.
  struct Fault {
    int32_t id = -1;
    uint64_t step = 0;
    std::string error;
  };
  std::vector<Fault> faults;
};

/// The robot groups the options' robots fill (none when robots_per_topic is 1). Throws
/// std::invalid_argument with one line when a group is hosted in part, or an id is past the run.
std::vector<bus::RobotGroup> hosted_groups(const AgentNodeOptions& o);

/// Serves until the world reports the run finished or failed, or stop is set. Throws
/// std::runtime_error when the world runs another configuration (run_hash differs). A brain
/// that fails (agents::BrainFault) is logged once on stderr; its frames are then answered with
/// a command the world refuses, so that its robot is held at once rather than waited for.
AgentStats run_agents(const agents::BrainFactory& brains, uint64_t run_hash,
                      const AgentNodeOptions& options, const std::atomic<bool>& stop);

}  // namespace levyswarm::agent_node
