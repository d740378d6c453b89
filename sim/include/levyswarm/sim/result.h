#pragma once
// What a trial gives: the result, its JSON line and the controller counters' JSON. Light on
// purpose (no world, no Bullet): a brain's process writes its counters with it, the front door
// and the experiments read results with it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "levyswarm/agents/controller.h"

namespace levyswarm::sim {

/// A target's outcome in the result.
struct TargetOutcome {
  int32_t id = -1;
  bool found = false;
  int32_t found_by = -1;     ///< robot id, -1 if not found
  double found_at_s = -1.0;  ///< simulated time, in seconds, -1 if not found
  uint64_t found_at_step = 0;
  uint32_t finds = 0;        ///< accepted claims (more than 1 only where targets regrow)
};

/// What a trial gives; printed as the run's JSON line.
/// A robot the world held still for some control steps (a missed deadline, a dead brain).
struct HeldRobot {
  int id = 0;
  uint64_t held_steps = 0;   ///< physics steps it stood still for want of a command
  double first_held_s = 0;   ///< simulated time of the first such step, s
  double last_held_s = 0;    ///< simulated time of the last such step, s
};

/// A brain that failed (agents::BrainFault): its robot stood still from then on.
struct BrainFaultRecord {
  int id = 0;             ///< robot id
  uint64_t step = 0;      ///< the step whose frame it could not answer
  std::string error;      ///< the one line of agents::BrainFault
};

struct RunResult {
  uint64_t seed = 0;
  int robots = 0;
  int targets = 0;
  std::string strategy;
  std::string brain;         ///< "python:FILE:CLASS"; empty (and not written) for the paper's
  std::string mode;          ///< "embedded" or "distributed"
  /// lockstep.actuation_delay_steps (control steps); written only when not 0.
  int actuation_delay_steps = 0;
  bool interrupted = false;  ///< stopped by SIGINT/SIGTERM before its end: not a result
  /// Every target found (where targets regrow: every target found at least once).
  bool all_found = false;
  /// Time of the last find, or the time limit if not all found; where targets regrow, the run's
  /// length (it runs to its limit: its measure is finds per hour).
  double search_time_s = 0;
  bool revisitable = false;  ///< targets regrow (sensors.targets.regrow_s > 0)
  uint64_t finds = 0;        ///< accepted claims over the run, every re-find included
  double sim_time_s = 0;     ///< simulated time at the end, in seconds
  uint64_t steps = 0;
  double wall_time_s = 0;    ///< wall-clock duration of the step loop (reporting only)
  uint64_t held_commands = 0;  ///< robot-steps held still for a missed deadline or a lost robot
  std::vector<HeldRobot> held_robots;  ///< who was held, by id (empty in a healthy run)
  std::vector<BrainFaultRecord> brain_faults;  ///< by robot id; written only when not empty
  uint64_t rejected_commands = 0;  ///< commands rejected (non-finite, bad stamp), never applied
  uint64_t claims_accepted = 0;
  uint64_t claims_rejected = 0;
  uint64_t state_hash = 0;   ///< hash of the final world and beacon state
  /// False when a sample the result depends on was lost or came from outside the run (a held or
  /// refused command, a command for a step never opened, a brain that failed).
  bool complete = true;
  std::string incomplete_reason;  ///< why not complete, one line; empty when complete
  /// The swarm's controller counters and time in each mode, summed over robots in id order;
  /// absent when the launcher did not host every brain (agents started by hand elsewhere).
  std::optional<agents::ControllerCounters> controller;
  std::vector<TargetOutcome> outcome;
};

/// Progress of a running trial, for display.
struct Progress {
  uint64_t step = 0;
  double sim_time_s = 0;
  double max_time_s = 0;
  int found = 0;
  int targets = 0;
};

/// The result as one line of JSON.
std::string to_json_line(const RunResult& r);

/// Counters as a JSON object (the run's "controller" field): integers, and time_in_mode_s by
/// mode name. Exact (an agent's counters file, summed by the launcher), or with the times as
/// the run line writes them (time_as_written).
nlohmann::ordered_json counters_json(const agents::ControllerCounters& c, bool times_as_written = false);

/// Inverse of counters_json; throws std::runtime_error naming a missing or mistyped field.
agents::ControllerCounters counters_from_json(const nlohmann::ordered_json& j);

/// The JSON line of a run with "controller" set to c (before "wall_time_s"), every other field
/// as it was, bit for bit.
std::string with_controller(const std::string& json_line, const agents::ControllerCounters& c);

}  // namespace levyswarm::sim
