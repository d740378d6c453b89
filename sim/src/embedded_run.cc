#include "levyswarm/sim/embedded_run.h"

#include <chrono>
#include <cmath>

#include "levyswarm/agents/rng.h"

namespace levyswarm::sim {

RunResult run_embedded(const Trial& trial, const EmbeddedRunOptions& options) {
  const world::Scenario& sc = trial.scenario;
  const auto& cfg = sc.config;
  const int n = static_cast<int>(sc.robot_starts.size());

  world::BeaconSet beacons = world::make_beacons(sc);
  const int target_count = static_cast<int>(beacons.targets().size());
  world::WorldState state = world::init_state(sc);

  std::vector<agents::ControllerState> brains(n);
  std::vector<Rng> rngs;
  rngs.reserve(n);
  for (int i = 0; i < n; ++i) rngs.push_back(Rng::for_robot(sc.seed, static_cast<uint32_t>(i)));

  std::vector<world::SensorReadings> readings;
  std::vector<world::BodyCommand> commands(n);
  std::vector<agents::Mode> modes(n, agents::Mode::kCollisionAvoidance);
  const auto max_steps = static_cast<uint64_t>(std::ceil(cfg.max_time_s / cfg.dt_s - 1e-9));

  const int period = trial.control_period_steps;
  const double control_dt_s = cfg.dt_s * period;

  const auto wall_start = std::chrono::steady_clock::now();
  // The loop the world process runs too (world/node): at a control step k, sense at state k,
  // think, judge claims against the ground truth of step k; then move. Claims change what is
  // sensed from the next control step on.
  while (!beacons.all_found() && state.step < max_steps) {
    if (options.stop_requested && *options.stop_requested) break;
    if (is_control_step(state.step, period)) {
      world::sense_all(sc, state, beacons, readings);
      for (int i = 0; i < n; ++i) {
        const agents::SensorFrame frame = to_frame(readings[i], cfg.ir.max_range_m);
        const agents::MotionCommand cmd =
            agents::step(trial.controller, brains[i], frame, control_dt_s, rngs[i]);
        commands[i] = to_body_command(cmd);
        modes[i] = brains[i].mode;
        if (cmd.claim_target) {
          const auto& body = state.bodies[i];
          if (cfg.underwater.enabled)
            beacons.claim_3d(i, *cmd.claim_target, body.x_m, body.y_m, body.z_m, state.step,
                             state.time_s, cfg.targets.sensing_range_m);
          else
            beacons.claim(i, *cmd.claim_target, body.x_m, body.y_m, state.step, state.time_s,
                          cfg.targets.sensing_range_m);
        }
      }
    }
    world::step(sc, state, commands);
    if (options.on_step) options.on_step(state, modes);
    if (options.on_progress && state.step % options.progress_every == 0)
      options.on_progress(
          {state.step, state.time_s, cfg.max_time_s, beacons.found_count(), target_count});
  }
  const auto wall_end = std::chrono::steady_clock::now();

  RunResult r;
  r.seed = sc.seed;
  r.robots = n;
  r.targets = target_count;
  r.strategy = trial.strategy;
  r.mode = "embedded";
  r.steps = state.step;
  r.sim_time_s = state.time_s;
  r.wall_time_s = std::chrono::duration<double>(wall_end - wall_start).count();
  fill_outcome(beacons, r);
  r.state_hash = final_hash(state, beacons);
  agents::ControllerCounters total;
  for (const auto& b : brains) agents::accumulate(total, b.counters);
  r.controller = total;
  return r;
}

}  // namespace levyswarm::sim
