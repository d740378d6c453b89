#pragma once
// The lines the world prints about a peer that does not take part as it should: a robot whose
// commands never arrive, a reader whose QoS can never match. Pure text, unit tested.

#include <cstdint>
#include <string>
#include <vector>

#include "lockstep_inbox.h"

namespace levyswarm::world_node {

/// One line on a robot the lockstep stopped waiting for (or waits for again), with the likely
/// causes. silent_after: the misses in a row that silenced it; step_deadline_s: each miss's wait.
std::string peer_change_notice(const PeerChange& change, int silent_after, double step_deadline_s);

/// A QoS policy by its Fast DDS id (eprosima::fastdds::dds::QosPolicyId_t), e.g. "RELIABILITY".
std::string qos_policy_name(uint32_t policy_id);

/// One line on a reader of robot's sensors topic whose QoS asked for more than the world's
/// writer offers (policy_id from on_offered_incompatible_qos); writer_reliable and
/// writer_transient_local: what that writer offers.
std::string incompatible_reader_notice(int robot, const std::string& topic, uint32_t policy_id,
                                       bool writer_reliable, bool writer_transient_local);

/// What a distributed run lost or took from outside it, for its result.
struct RunLosses {
  uint64_t held = 0;          ///< robot-control-steps held for want of a command
  std::vector<int> held_ids;  ///< the robots held, ascending
  uint64_t rejected = 0;      ///< commands refused by bus::check_command
  uint64_t foreign = 0;       ///< commands for a step the run never opened
  uint64_t conflicting = 0;   ///< second, different answers to a step
  uint64_t other_run = 0;     ///< commands from a participant of another run, dropped
  uint64_t other_run_beacons = 0;  ///< beacon states from a participant of another run, dropped
  uint64_t late_claims = 0;  ///< claims the beacon heard after their step was judged: never used
};

/// The result's incomplete_reason: one line naming every loss; empty when there is none.
std::string incomplete_reason(const RunLosses& losses);

}  // namespace levyswarm::world_node
