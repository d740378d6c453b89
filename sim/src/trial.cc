#include "levyswarm/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "levyswarm/agents/rng.h"

namespace levyswarm::sim {

Trial make_trial(const config::RunConfig& run) {
  Trial t;
  t.scenario = world::build_scenario(run.scenario, run.seed);
  t.controller = config::controller_for(run);
  t.strategy = std::string(agents::to_string(run.strategy));
  t.control_period_steps = run.control_period_steps;
  t.actuation_delay_steps = run.actuation_delay_steps;
  t.brain = run.brain;
  return t;
}


uint64_t final_hash(const world::WorldState& state, const world::BeaconSet& beacons) {
  return mix64(world::state_hash(state) ^ mix64(world::beacon_hash(beacons)));
}

void fill_outcome(const world::BeaconSet& beacons, RunResult& r) {
  r.outcome.clear();
  r.claims_accepted = beacons.counters().accepted;
  r.claims_rejected = beacons.counters().too_far + beacons.counters().unknown_target;
  r.revisitable = beacons.regrow_steps() > 0;
  r.finds = beacons.finds();
  double last = 0.0;
  for (const auto& t : beacons.targets()) {
    r.outcome.push_back({t.id, t.found, t.found_by, t.found_at_s, t.found_at_step, t.finds});
    if (t.found) last = std::max(last, t.found_at_s);
  }
  if (r.revisitable) {  // it ran to its limit; found means found at least once
    r.all_found = std::all_of(r.outcome.begin(), r.outcome.end(), [](const TargetOutcome& t) { return t.finds > 0; });
    r.search_time_s = r.sim_time_s;
    return;
  }
  r.all_found = beacons.all_found();
  r.search_time_s = r.all_found ? last : r.sim_time_s;
}

}  // namespace levyswarm::sim
