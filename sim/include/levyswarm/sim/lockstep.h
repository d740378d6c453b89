#pragma once
// The lockstep core: one trial's world and beacons, advanced one physics step at a time. The
// embedded run (sim/src/embedded_run.cc) and levyswarm-world (world/node/world_node.cc) are two
// drivers of this one step (STYLE.md, item 15): they differ only in who answers the sensors.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "levyswarm/sim/trial.h"
#include "levyswarm/world/beacon.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"

namespace levyswarm::sim {

class Lockstep {
 public:
  /// The brains' answer to a control step: commands[i] for robot i from frames[i], both
  /// indexed by robot id. Commands left untouched hold from the last control step.
  using Decide = std::function<void(const std::vector<agents::SensorFrame>& frames,
                                    std::vector<agents::BodyCommand>& commands)>;

  /// The trial's scenario at step 0 and its beacons; trial must outlive this.
  explicit Lockstep(const Trial& trial);

  /// True when every target is found or the time limit is reached: no step is left.
  bool finished() const { return beacons_.all_found() || state_.step >= max_steps_; }

  /// True when the next step is a control step (sensors read, commands given).
  bool at_control_step() const { return is_control_step(state_.step, trial_.control_period_steps); }

  /// One physics step: at a control step every body senses the current state and decide
  /// answers; then the physics moves by dt with the latest commands.
  void step(const Decide& decide);

  /// A robot's claim of a target, judged against the ground truth of the current step (call it
  /// from decide, before the physics moves). Claims change what is sensed from the next
  /// control step on.
  void claim(int robot, int32_t target_id);

  /// Replaces the beacons by a state judged elsewhere (the beacon process of a distributed run).
  void set_beacons(world::BeaconSet beacons) { beacons_ = std::move(beacons); }

  const world::WorldState& state() const { return state_; }
  const world::BeaconSet& beacons() const { return beacons_; }
  const Trial& trial() const { return trial_; }
  int robots() const { return static_cast<int>(trial_.scenario.robot_starts.size()); }
  /// Simulated time between control steps, in seconds.
  double control_dt_s() const { return trial_.scenario.config.dt_s * trial_.control_period_steps; }
  Progress progress() const;

  /// The trial's result so far: counts, outcome and hash; mode ("embedded" or "distributed") and
  /// the step loop's wall time in seconds come from the driver.
  RunResult result(std::string mode, double wall_time_s) const;

 private:
  const Trial& trial_;
  world::BeaconSet beacons_;
  world::WorldState state_;
  uint64_t max_steps_ = 0;
  std::vector<agents::SensorFrame> frames_;
  std::vector<agents::BodyCommand> commands_;
};

}  // namespace levyswarm::sim
