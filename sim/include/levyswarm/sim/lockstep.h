#pragma once
// The lockstep core: one trial's world and beacons, advanced one physics step at a time. The
// embedded run (sim/src/embedded_run.cc) and levyswarm-world (world/node/world_node.cc) are two
// drivers of this one step (STYLE.md, item 15): they differ only in who answers the sensors.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "levyswarm/sim/trial.h"
#include "levyswarm/world/beacon.h"
#include "levyswarm/world/sensors.h"
#include "levyswarm/world/world.h"

namespace levyswarm::sim {

/// The actuation delay's rule (lockstep.actuation_delay_steps = d; DESIGN.md, "Lockstep with
/// actuation delay"): a brain's answer to the frames of control step k, its motion and its claim
/// alike, acts at control step k + d, exactly as an answer given there with no delay would: the
/// motion drives the physics from that step on, the claim is judged against that step's ground
/// truth. Before the first answer acts (the first d control steps) every body stands still.
/// With d = 0 the answer acts at the step it was asked at (the paper's lockstep).
class Lockstep {
 public:
  /// A control step: frames[i] is robot i's reading of the current step, to be answered; the
  /// driver fills commands[i] with robot i's answer to the frames of answered_step(), if any
  /// (with a delay those were read d control steps ago), and judges its claims (claim()).
  /// Commands left untouched hold from the last control step.
  using Decide = std::function<void(const std::vector<agents::SensorFrame>& frames,
                                    std::vector<agents::BodyCommand>& commands)>;

  /// The trial's scenario at step 0 and its beacons; trial must outlive this.
  explicit Lockstep(const Trial& trial);

  /// True when every target is found (unless targets regrow: then a trial runs to its limit) or
  /// the time limit is reached: no step is left.
  bool finished() const {
    return (beacons_.regrow_steps() == 0 && beacons_.all_found()) || state_.step >= max_steps_;
  }

  /// True when the next step is a control step (sensors read, commands given).
  bool at_control_step() const { return is_control_step(state_.step, trial_.control_period_steps); }

  /// One physics step: at a control step the targets due to regrow are re-armed, every body
  /// senses the current state and decide answers; then the physics moves by dt with the latest
  /// commands.
  void step(const Decide& decide);

  /// Control steps from a frame to the step its answer acts at (d).
  int actuation_delay_steps() const { return trial_.actuation_delay_steps; }
  /// Physics steps from a frame to the step its answer acts at (d x control period).
  uint64_t delay_physics_steps() const {
    return static_cast<uint64_t>(trial_.actuation_delay_steps) * static_cast<uint64_t>(trial_.control_period_steps);
  }
  /// At a control step: the step whose frames' answers act now (the current step less the
  /// delay), or none while the first answers are still in flight.
  std::optional<uint64_t> answered_step() const {
    const uint64_t lag = delay_physics_steps();
    if (state_.step < lag) return std::nullopt;
    return state_.step - lag;
  }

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
