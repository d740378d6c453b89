#pragma once
// A robot's brain as the drivers see it: a frame in, a command out, nothing else (DESIGN.md,
// "Processes and the bus"). The embedded run, levyswarm-agent and a bridged robot's agent all
// host brains through this one seam; the paper's controller is one brain, a Python class
// (agents/python) is another.

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "levyswarm/agents/controller.h"

namespace levyswarm::agents {

/// A brain that cannot answer: an exception in its code, a wrong answer, a step past its
/// deadline. what() is one line naming the robot, and for a Python brain its file and line.
/// The host holds the robot still from then on and says the run is incomplete.
class BrainFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Brain {
 public:
  virtual ~Brain() = default;
  /// One control step of duration dt_s. Throws BrainFault when the brain cannot answer.
  virtual MotionCommand step(const SensorFrame& frame, double dt_s) = 0;
  /// The state of Fig. 4 the brain is in, for viewers (a brain without those states says
  /// kCollisionAvoidance, "walking").
  virtual Mode mode() const { return Mode::kCollisionAvoidance; }
  /// The paper's controller's counters; null for a brain that keeps none.
  virtual const ControllerCounters* counters() const { return nullptr; }
};

/// Makes robot robot_id's brain for trial seed trial_seed; its random stream is
/// Rng::for_robot(trial_seed, robot_id), the same in every way of running.
using BrainFactory = std::function<std::unique_ptr<Brain>(int32_t robot_id, uint64_t trial_seed)>;

/// The paper's controller (controller.h) with params, one Controller shared by every robot.
BrainFactory controller_brains(const ControllerParams& params);

}  // namespace levyswarm::agents
