#pragma once
// The world process on the bus: hosts the physics and the sensors, and runs the lockstep
// (DESIGN.md, "Time: lockstep and real time").

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "levyswarm/sim/embedded_run.h"
#include "levyswarm/bus/exit_codes.h"
#include "levyswarm/bus/participant.h"
#include "levyswarm/bus/topics.h"

namespace levyswarm::world_node {

/// The discovery barrier timed out (its message names who is missing); levyswarm-world exits
/// with bus::kExitDiscoveryFailed for it.
struct DiscoveryFailed : bus::ExitError {
  explicit DiscoveryFailed(const std::string& what) : bus::ExitError(bus::kExitDiscoveryFailed, what) {}
};

/// Wall-clock timing of one run of the world, for benchmarks (never part of the result).
struct StepTiming {
  double discovery_s = 0;        ///< from run_world's start to the discovery barrier's end
  double first_step_s = 0;       ///< from run_world's start to the end of the first step
  double first_step_unix_s = 0;  ///< the same moment as Unix time (to compare with a launcher)
  uint64_t steps = 0;            ///< physics steps done
  double loop_s = 0;             ///< wall time of the step loop
  double step_ms_median = 0;     ///< per physics step, over control cycles (cycle / period)
  double step_ms_p99 = 0;
  uint64_t resends = 0;          ///< sensor frames sent again to robots that had not answered
  double round_trip_ms_median = 0;  ///< robots' smoothed frame-to-answer time, their median
};

/// Commands the world refused during a run, by reason (never applied to the physics).
struct CommandCounts {
  uint64_t bad_stamp = 0;     ///< negative, malformed, or not a whole step
  uint64_t non_finite = 0;    ///< NaN or Inf
  uint64_t out_of_range = 0;  ///< beyond bus::kMaxCommandSpeedMps / kMaxCommandTurnRadps
  uint64_t stale = 0;         ///< for a step that is not open, or a second one for a step
  uint64_t bad_group = 0;     ///< a group's samples whose ids do not pair with their commands
};

struct WorldNodeOptions {
  bus::BusOptions bus;
  /// Wall-clock time the discovery barrier waits without any robot or the beacon newly matched,
  /// in seconds (from the last match, so a slow but steady start of many processes succeeds).
  double discovery_timeout_s = 60.0;
  /// Wall-clock time a robot may take to answer a step before it is held still, in seconds.
  double step_deadline_s = 5.0;
  /// Wall-clock time to wait for the beacon to judge a step's claims, in seconds.
  double beacon_timeout_s = 10.0;
  /// Wall-clock time after which a robot that has not answered gets its sensors again, in
  /// seconds, or the robot's measured round trip (smoothed, plus four deviations) when longer;
  /// doubles at each resend up to 1 s (sensors and commands travel best effort).
  double resend_after_s = 0.05;
  /// lockstep.robots_per_topic: 1, a pair of topics per robot; K > 1, per group of K robots
  /// (bus::robot_groups), which needs every robot simulated here.
  int robots_per_topic = 1;
  /// At most this many simulated seconds per wall-clock second, so that a person can watch
  /// (0: as fast as it goes). Only waits: nothing simulated depends on it.
  double pace = 0.0;
  /// Recorders and viewers to wait for (readers of rt/swarm/arena) before the first step, so
  /// that a run's own recording is complete from step 0.
  int observers = 0;
  /// The robots this world simulates (mixed swarms: the others are real, their bodies are
  /// levyswarm-bridge processes). Empty: all. An unsimulated robot's body stands still at its
  /// start pose, is not waited for, and gets no sensor frames from the world.
  std::vector<int32_t> simulated_ids;
  std::function<void(const sim::Progress&)> on_progress;
  std::function<void(const world::WorldState&)> on_step;  ///< after every physics step, if set
  std::function<void(const StepTiming&)> on_timing;       ///< once at the end, if set
  std::function<void(const CommandCounts&)> on_commands;  ///< once at the end, if set
  /// A peer that does not take part as it should (a robot silent while matched, a reader whose
  /// QoS never matches), one line each time; may be called from the bus's threads.
  std::function<void(const std::string&)> on_notice;
};

/// The simulated robots by the topics they share: one robot each, or the groups of
/// lockstep.robots_per_topic (bus::robot_groups), which only a world simulating every robot has.
/// Throws std::invalid_argument with one line for an id past the run or a group with a bridge.
std::vector<bus::RobotGroup> simulated_units(const std::vector<int32_t>& simulated_ids, int robots,
                                             int robots_per_topic);

/// Runs one trial as the world process. Returns the same result as sim::run_embedded for the
/// same trial when every robot answers in time. Throws DiscoveryFailed with one line when a
/// robot or the beacon never appears, naming them; bus::BusError or std::runtime_error else.
sim::RunResult run_world(const sim::Trial& trial, uint64_t run_hash, const WorldNodeOptions& options,
                         const std::atomic<bool>& stop_requested);

}  // namespace levyswarm::world_node
