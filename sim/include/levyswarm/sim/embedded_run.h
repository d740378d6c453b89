#pragma once
// One trial with world, beacons and every controller in one process (the embedded mode). The
// distributed mode runs the same libraries in separate processes and must give the same result.

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "levyswarm/agents/brain.h"
#include "levyswarm/agents/controller.h"
#include "levyswarm/sim/trial.h"
#include "levyswarm/world/world.h"

namespace levyswarm::sim {

/// Per-step observer: the world state after a step and every robot's controller mode.
using StepObserver = std::function<void(const world::WorldState&, const std::vector<agents::Mode>&)>;

struct EmbeddedRunOptions {
  StepObserver on_step;                          ///< called after every step, if set
  std::function<void(const Progress&)> on_progress;  ///< called about every progress_every steps
  uint64_t progress_every = 1000;
  const std::atomic<bool>* stop_requested = nullptr;  ///< set asynchronously (SIGINT) to stop
  /// The robots' brains; unset: the paper's controller with trial.controller.
  agents::BrainFactory brains;
  /// Called once per brain that fails (agents::BrainFault), as it fails.
  std::function<void(const BrainFaultRecord&)> on_brain_fault;
};

/// Runs one trial until every target is found or max_time_s passes. A brain that fails holds
/// its robot still for the rest of the run (counted as held, the run incomplete); the others go on.
RunResult run_embedded(const Trial& trial, const EmbeddedRunOptions& options = {});

}  // namespace levyswarm::sim
