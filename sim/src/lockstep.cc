#include "levyswarm/sim/lockstep.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace levyswarm::sim {

Lockstep::Lockstep(const Trial& trial)
    : trial_(trial),
      beacons_(world::make_beacons(trial.scenario)),
      state_(world::init_state(trial.scenario)),
      max_steps_(static_cast<uint64_t>(
          std::ceil(trial.scenario.config.max_time_s / trial.scenario.config.dt_s - 1e-9))),
      commands_(trial.scenario.robot_starts.size()) {}

void Lockstep::step(const Decide& decide) {
  const world::Scenario& sc = trial_.scenario;
  if (at_control_step()) {
    // The beacon process re-arms at the same control steps, before it judges their claims.
    beacons_.rearm(state_.step);
    world::sense_all(sc, state_, beacons_, frames_);
    for (auto& f : frames_) f.dt_s = control_dt_s();
    decide(frames_, commands_);
    // No answer acts before its delay: the bodies stand still (not held) until the first does.
    if (!answered_step()) std::fill(commands_.begin(), commands_.end(), agents::BodyCommand{});
  }
  world::step(sc, state_, commands_);
}

void Lockstep::claim(int robot, int32_t target_id) {
  const auto& body = state_.bodies[static_cast<std::size_t>(robot)];
  beacons_.claim(robot, target_id, body.x_m, body.y_m, body.z_m, state_.step, state_.time_s,
                 trial_.scenario.config.targets.sensing_range_m);
}

Progress Lockstep::progress() const {
  return {state_.step, state_.time_s, trial_.scenario.config.max_time_s, beacons_.found_count(),
          static_cast<int>(beacons_.targets().size())};
}

RunResult Lockstep::result(std::string mode, double wall_time_s) const {
  RunResult r;
  r.seed = trial_.scenario.seed;
  r.robots = robots();
  r.targets = static_cast<int>(beacons_.targets().size());
  r.strategy = trial_.strategy;
  r.brain = trial_.brain;
  r.mode = std::move(mode);
  r.actuation_delay_steps = trial_.actuation_delay_steps;
  r.steps = state_.step;
  r.sim_time_s = state_.time_s;
  r.wall_time_s = wall_time_s;
  fill_outcome(beacons_, r);
  r.state_hash = final_hash(state_, beacons_);
  return r;
}

}  // namespace levyswarm::sim
