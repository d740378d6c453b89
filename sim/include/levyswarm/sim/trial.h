#pragma once
// A trial: a scenario from a seed, and the controller every robot runs. Shared by the embedded
// run and the world process; what it gives is result.h.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "levyswarm/agents/controller.h"
#include "levyswarm/config/loader.h"
#include "levyswarm/sim/result.h"
#include "levyswarm/world/beacon.h"
#include "levyswarm/world/scenario.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"

namespace levyswarm::sim {

/// Everything a trial is built from.
struct Trial {
  world::Scenario scenario;
  agents::ControllerParams controller;
  std::string strategy;
  int control_period_steps = 1;  ///< physics steps per control step
  /// Control steps from a frame to the step its answer acts at (Lockstep's rule).
  int actuation_delay_steps = 0;
  std::string brain;  ///< "python:FILE:CLASS", or empty for the paper's controller
};

/// True when step k is a control step (sensors read, commands given).
inline bool is_control_step(uint64_t k, int period) { return k % static_cast<uint64_t>(period) == 0; }

/// Builds the scenario of (run, run.seed) and the controller every robot uses.
Trial make_trial(const config::RunConfig& run);

/// Combined hash of the final world state and the beacons.
uint64_t final_hash(const world::WorldState& state, const world::BeaconSet& beacons);

/// The outcome of every target and the summary fields of a finished trial.
void fill_outcome(const world::BeaconSet& beacons, RunResult& result);

}  // namespace levyswarm::sim
