#pragma once
// The beacon service on the bus: hosts the targets, judges claims against the world's ground
// truth, and broadcasts every target's state (the repelling pheromone) on rt/swarm/beacons.
//
// Evidence for a claim: the claimant's pose in rt/swarm/ground_truth at the claim's step. A
// robot cannot lie about where it is, because the pose comes from the world, not the robot; a
// real-robot deployment replaces ground truth with the beacon's own range measurement.
//
// Lockstep: the beacon acknowledges each claim on receipt (rt/swarm/claim_acks); the brain sends
// its command only after the ack, so once the world has every command of step k (and says so by
// publishing rt/clock past k), every claim of step k is here. The beacon then judges them in
// robot-id order, as the embedded run does, and publishes closed_step = k. With an actuation
// delay of d control steps, a claim made from step k's frame acts at step k + d: it is judged
// there, against that step's ground truth (sim::Lockstep's rule).

#include <atomic>
#include <cstdint>
#include <string>

#include "levyswarm/bus/participant.h"
#include "levyswarm/world/scenario.h"

namespace levyswarm::beacon_node {

struct BeaconNodeOptions {
  bus::BusOptions bus;
  int control_period_steps = 1;
  int actuation_delay_steps = 0;  ///< lockstep.actuation_delay_steps, in control steps
  /// If set, every judged claim is persisted here (write, fsync, rename), and a beacon
  /// restarted mid-run with the same file restores every target's state from it. Removed at
  /// the end of the run.
  std::string state_file;
};

/// Counters of one beacon run, for its log line.
struct BeaconStats {
  uint64_t claims = 0;
  uint64_t accepted = 0;
  uint64_t rejected = 0;  ///< too far, unknown target, or unknown robot
  uint64_t late = 0;      ///< arrived after their step was closed
  uint64_t other_run = 0; ///< claims, truth and clock samples of another run, ignored
  bool restored = false;  ///< started from a state file of the running trial
  int restored_found = 0; ///< targets found in that file
};

/// Serves until the world reports the run finished (or failed), or stop is set.
BeaconStats run_beacon(const world::Scenario& scenario, uint64_t run_hash,
                       const BeaconNodeOptions& options, const std::atomic<bool>& stop);

}  // namespace levyswarm::beacon_node
