#include "peer_notice.h"

#include <cstdio>

namespace levyswarm::world_node {

std::string peer_change_notice(const PeerChange& c, int silent_after, double step_deadline_s) {
  const std::string who = "robot " + std::to_string(c.robot) + ": ";
  const std::string topic = "rt/robot_" + std::to_string(c.robot) + "/cmd_motion";
  switch (c.kind) {
    case PeerChange::Kind::kSilent: {
      char wait[32];
      std::snprintf(wait, sizeof wait, "%g", step_deadline_s);
      return who + "a writer of " + topic + " is matched, but no command arrived for " +
             std::to_string(silent_after) + " steps in a row (to step " + std::to_string(c.step) +
             ", " + wait + " s each); no longer waited for: held still and counted each step until a "
             "command of its answers an open step. Likely causes: a writer that sends only XCDR2 "
             "(Fast DDS 2.9 matches it and drops its samples: give it XCDR1), a QoS that never "
             "delivers, or a dead or stopped process";
    }
    case PeerChange::Kind::kAnswers:
      return who + "answered again at step " + std::to_string(c.step) + "; waited for again";
    case PeerChange::Kind::kRematched:
      return who + "its command writers changed at step " + std::to_string(c.step) +
             " (a restarted or another brain); waited for again";
  }
  return who;
}

std::string qos_policy_name(uint32_t id) {
  // eprosima::fastdds::dds::QosPolicyId_t (QosPolicies.hpp), the policies a reader can ask for.
  switch (id) {
    case 2: return "DURABILITY";
    case 3: return "PRESENTATION";
    case 4: return "DEADLINE";
    case 5: return "LATENCY_BUDGET";
    case 6: return "OWNERSHIP";
    case 8: return "LIVELINESS";
    case 10: return "PARTITION";
    case 11: return "RELIABILITY";
    case 12: return "DESTINATION_ORDER";
    case 23: return "DATA_REPRESENTATION";
    case 24: return "TYPE_CONSISTENCY_ENFORCEMENT";
    case 25: return "DISABLE_POSITIVE_ACKS";
    default: return "QoS policy " + std::to_string(id);
  }
}

std::string incompatible_reader_notice(int robot, const std::string& topic, uint32_t policy_id,
                                       bool writer_reliable, bool writer_transient_local) {
  std::string asked, offered;
  if (policy_id == 11 && !writer_reliable) {
    asked = "RELIABLE";
    offered = "sensors are BEST_EFFORT";
  } else if (policy_id == 2 && !writer_transient_local) {
    asked = "TRANSIENT_LOCAL or stronger durability";
    offered = "sensors are VOLATILE";
  } else {
    asked = "an incompatible " + qos_policy_name(policy_id);
    offered = std::string("sensors are ") + (writer_reliable ? "RELIABLE" : "BEST_EFFORT") + ", " +
              (writer_transient_local ? "TRANSIENT_LOCAL" : "VOLATILE");
  }
  return "robot " + std::to_string(robot) + ": a reader of " + topic + " asked for " + asked + "; " +
         offered + " (it never matches: ask for best effort, volatile)";
}

std::string incomplete_reason(const RunLosses& l) {
  std::string out;
  auto add = [&out](const std::string& part) { out += (out.empty() ? "" : "; ") + part; };
  if (l.held) {
    std::string ids;
    for (std::size_t i = 0; i < l.held_ids.size() && i < 10; ++i)
      ids += (i ? ", " : "") + std::to_string(l.held_ids[i]);
    if (l.held_ids.size() > 10) ids += ", ... (" + std::to_string(l.held_ids.size()) + " in all)";
    add(std::to_string(l.held) + " commands missing, their robots held still (robot" +
        (l.held_ids.size() == 1 ? " " : "s ") + ids + ": silent, stopped, killed or late)");
  }
  if (l.rejected)
    add(std::to_string(l.rejected) + " commands refused (bad stamp, non-finite, out of range, or in a malformed group sample)");
  if (l.foreign)
    add(std::to_string(l.foreign) + " commands for steps this run never opened (another run on this domain?)");
  if (l.conflicting)
    add(std::to_string(l.conflicting) +
        " answers differing from the one used for their step (two brains for one robot: another run on this domain?)");
  if (l.other_run)
    add(std::to_string(l.other_run) +
        " commands from a brain of another run on this domain (another seed or flags), never used");
  if (l.other_run_beacons)
    add(std::to_string(l.other_run_beacons) + " beacon states from another run on this domain, never used");
  if (l.late_claims)
    add(std::to_string(l.late_claims) +
        " claims reached the beacon after their step was judged (delayed or cut off on the way), never used");
  return out;
}

}  // namespace levyswarm::world_node
