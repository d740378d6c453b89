#include "levyswarm/sim/embedded_run.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <optional>
#include <map>
#include <memory>

#include "levyswarm/sim/lockstep.h"

namespace levyswarm::sim {

RunResult run_embedded(const Trial& trial, const EmbeddedRunOptions& options) {
  Lockstep core(trial);
  const int n = core.robots();
  const double control_dt_s = core.control_dt_s();

  const agents::BrainFactory make = options.brains ? options.brains : agents::controller_brains(trial.controller);
  std::vector<std::unique_ptr<agents::Brain>> brains;
  brains.reserve(n);
  for (int i = 0; i < n; ++i) brains.push_back(make(i, trial.scenario.seed));
  std::vector<agents::Mode> modes(n, agents::Mode::kCollisionAvoidance);
  std::vector<BrainFaultRecord> faults;
  std::vector<bool> dead(n, false);
  std::map<int, HeldRobot> held;
  uint64_t held_commands = 0;

  // Every brain answers in this process, in id order, as soon as it is asked; its answer acts
  // d control steps later (Lockstep's rule), where a claim is judged against that step's
  // ground truth. A dead brain's robot is held, as the world holds a robot whose command never
  // comes.
  struct Answers {
    std::vector<agents::BodyCommand> commands;
    std::vector<std::optional<int32_t>> claims;
  };
  std::deque<Answers> in_flight;  // oldest first: d of them between control steps
  std::vector<Answers> spare;     // emptied ones, to keep their capacity
  const Lockstep::Decide think = [&](const std::vector<agents::SensorFrame>& frames,
                                     std::vector<agents::BodyCommand>& commands) {
    const world::WorldState& s = core.state();
    Answers a;
    if (!spare.empty()) {
      a = std::move(spare.back());
      spare.pop_back();
    }
    a.commands.resize(n);
    a.claims.assign(n, std::nullopt);
    for (int i = 0; i < n; ++i) {
      if (!dead[i]) {
        try {
          const agents::MotionCommand cmd = brains[i]->step(frames[i], control_dt_s);
          a.commands[i] = cmd;  // the body command, without the claim
          a.claims[i] = cmd.claim_target;
          modes[i] = brains[i]->mode();
          continue;
        } catch (const agents::BrainFault& e) {
          dead[i] = true;
          faults.push_back({i, s.step, e.what()});
          if (options.on_brain_fault) options.on_brain_fault(faults.back());
        }
      }
      a.commands[i] = agents::BodyCommand{};
      a.commands[i].held = true;
    }
    in_flight.push_back(std::move(a));
    if (!core.answered_step()) return;  // the first answers are still on their way
    Answers& due = in_flight.front();
    for (int i = 0; i < n; ++i) {
      commands[i] = due.commands[i];
      if (due.claims[i]) core.claim(i, *due.claims[i]);
      if (!commands[i].held) continue;
      auto [it, first] = held.try_emplace(i);
      if (first) it->second.first_held_s = s.time_s;
      it->second.id = i;
      it->second.held_steps += static_cast<uint64_t>(trial.control_period_steps);
      it->second.last_held_s = s.time_s;
      ++held_commands;  // one per robot and control step, as the world counts them
    }
    spare.push_back(std::move(due));
    in_flight.pop_front();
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
  r.held_commands = held_commands;
  for (const auto& [id, h] : held) r.held_robots.push_back(h);
  std::sort(faults.begin(), faults.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  r.brain_faults = faults;
  if (!faults.empty()) {
    r.complete = false;
    r.incomplete_reason = std::to_string(faults.size()) + " brain" + (faults.size() == 1 ? "" : "s") +
                          " failed, their robots held still (first: " + faults.front().error + ")";
  }
  // The paper's controller's counters, summed in id order; none when a brain keeps none.
  agents::ControllerCounters total;
  bool counted = true;
  for (const auto& b : brains) {
    if (const auto* c = b->counters()) agents::accumulate(total, *c);
    else counted = false;
  }
  if (counted) r.controller = total;
  return r;
}

}  // namespace levyswarm::sim
