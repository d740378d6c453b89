#include "levyswarm/sim/embedded_run.h"

#include <chrono>

#include "levyswarm/agents/rng.h"
#include "levyswarm/sim/lockstep.h"

namespace levyswarm::sim {

RunResult run_embedded(const Trial& trial, const EmbeddedRunOptions& options) {
  Lockstep core(trial);
  const int n = core.robots();
  const double control_dt_s = core.control_dt_s();

  std::vector<agents::ControllerState> brains(n);
  std::vector<Rng> rngs;
  rngs.reserve(n);
  for (int i = 0; i < n; ++i) rngs.push_back(Rng::for_robot(trial.scenario.seed, static_cast<uint32_t>(i)));
  std::vector<agents::Mode> modes(n, agents::Mode::kCollisionAvoidance);
  const agents::Controller controller(trial.controller);

  // Every brain answers in this process, in id order; a claim is judged at once, against the
  // ground truth of the step it was made at.
  const Lockstep::Decide think = [&](const std::vector<agents::SensorFrame>& frames,
                                     std::vector<agents::BodyCommand>& commands) {
    for (int i = 0; i < n; ++i) {
      const agents::MotionCommand cmd =
          controller.step(brains[i], frames[i], control_dt_s, rngs[i]);
      commands[i] = cmd;  // the body command, without the claim
      modes[i] = brains[i].mode;
      if (cmd.claim_target) core.claim(i, *cmd.claim_target);
    }
  };

  const auto wall_start = std::chrono::steady_clock::now();
  while (!core.finished()) {
    if (options.stop_requested && *options.stop_requested) break;
    core.step(think);
    if (options.on_step) options.on_step(core.state(), modes);
    if (options.on_progress && core.state().step % options.progress_every == 0)
      options.on_progress(core.progress());
  }
  const auto wall_end = std::chrono::steady_clock::now();

  RunResult r = core.result("embedded", std::chrono::duration<double>(wall_end - wall_start).count());
  agents::ControllerCounters total;
  for (const auto& b : brains) agents::accumulate(total, b.counters);
  r.controller = total;
  return r;
}

}  // namespace levyswarm::sim
